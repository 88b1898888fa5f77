#pragma once
// Contact records and the global contact graph (§4.2.3): each contact (type, vertex and its polygon,
// edge and its polygon, point) sits in one global list and is attached to both bodies involved, so it
// can be reached globally or per body. As the simulation runs the graph is re-verified and a contact is
// deleted when its point has left its edge (or the features separated). The penalty method keeps its
// normal and tangential forces f_n, f_t on the record (eq. 4.18).
#include "core/push/collide.h"

#include <map>
#include <string>
#include <vector>

namespace lcnp {

struct ContactRecord {
  int id = -1;
  ContactConstraint geometry;  // contact (type, vertex, edge, obstacle id, point) + normal + gap
  double f_n = 0;              // penalty normal force (≥ 0, along geometry.normal), N
  double f_t = 0;              // penalty tangential force (along perpLeft(normal)), N
};

class ContactGraph {
 public:
  /// `object_id` names the pushed body (obstacles are named by their ids).
  explicit ContactGraph(std::string object_id = "object") : object_id_(std::move(object_id)) {}

  const std::string& objectId() const { return object_id_; }
  const std::vector<ContactRecord>& contacts() const { return records_; }
  bool empty() const { return records_.empty(); }
  /// Ids of the contacts attached to a body (the pushed object or an obstacle id).
  std::vector<int> contactsOf(const std::string& body) const;
  const ContactRecord* find(int id) const;
  ContactRecord* find(int id);

  /// Adds a contact unless the same (obstacle, type, vertex, edge) is present (then refreshes its
  /// geometry, keeping its forces). Returns its id.
  int add(const ContactConstraint& c);
  void remove(int id);
  void clear();

  /// Re-verifies every contact at the object's new pose: refreshes point, normal and gap, deletes a
  /// contact whose point is no longer within its edge or whose gap exceeds `tolerance`, then adds the
  /// contacts found by contactsAt within `tolerance`. Returns the number deleted.
  int update(const PreparedObject& object, const Pose2& pose, const ObstacleField& field,
             double tolerance);

  /// The per-body attachment lists match the global list exactly (every record attached to its two
  /// bodies, nothing dangling, no duplicate features). For tests and debug checks.
  bool consistent() const;
  /// The contacts as the push contract reports them.
  std::vector<CollisionContact> collisionContacts() const;

 private:
  std::string object_id_;
  int next_id_ = 0;
  std::vector<ContactRecord> records_;
  std::map<std::string, std::vector<int>> by_body_;
  void attach(const std::string& body, int id);
  void detach(const std::string& body, int id);
};

} // namespace lcnp
