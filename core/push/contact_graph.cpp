#include "core/push/contact_graph.h"

#include <algorithm>
#include <set>
#include <tuple>

namespace lcnp {

namespace {
bool sameFeatures(const CollisionContact& a, const CollisionContact& b) {
  return a.obstacle_id == b.obstacle_id && a.type == b.type && a.vertex == b.vertex && a.edge == b.edge;
}
} // namespace

std::vector<int> ContactGraph::contactsOf(const std::string& body) const {
  auto it = by_body_.find(body);
  return it == by_body_.end() ? std::vector<int>{} : it->second;
}

const ContactRecord* ContactGraph::find(int id) const {
  for (const ContactRecord& r : records_)
    if (r.id == id) return &r;
  return nullptr;
}

ContactRecord* ContactGraph::find(int id) {
  for (ContactRecord& r : records_)
    if (r.id == id) return &r;
  return nullptr;
}

void ContactGraph::attach(const std::string& body, int id) { by_body_[body].push_back(id); }

void ContactGraph::detach(const std::string& body, int id) {
  auto it = by_body_.find(body);
  if (it == by_body_.end()) return;
  auto& v = it->second;
  v.erase(std::remove(v.begin(), v.end(), id), v.end());
  if (v.empty()) by_body_.erase(it);
}

int ContactGraph::add(const ContactConstraint& c) {
  for (ContactRecord& r : records_) {
    if (sameFeatures(r.geometry.contact, c.contact)) {
      r.geometry = c;
      return r.id;
    }
  }
  ContactRecord r;
  r.id = next_id_++;
  r.geometry = c;
  records_.push_back(r);
  attach(object_id_, r.id);
  attach(c.contact.obstacle_id, r.id);
  return r.id;
}

void ContactGraph::remove(int id) {
  auto it = std::find_if(records_.begin(), records_.end(), [id](const ContactRecord& r) { return r.id == id; });
  if (it == records_.end()) return;
  detach(object_id_, id);
  detach(it->geometry.contact.obstacle_id, id);
  records_.erase(it);
}

void ContactGraph::clear() {
  records_.clear();
  by_body_.clear();
}

int ContactGraph::update(const PreparedObject& object, const Pose2& pose, const ObstacleField& field,
                         double tolerance) {
  std::vector<int> gone;
  for (ContactRecord& r : records_) {
    auto c = evaluateContact(object, pose, field, r.geometry.obstacle, r.geometry.contact, tolerance);
    if (c) r.geometry = *c;
    else gone.push_back(r.id);
  }
  for (int id : gone) remove(id);
  for (const ContactConstraint& c : contactsAt(object, pose, field, tolerance)) add(c);
  return static_cast<int>(gone.size());
}

bool ContactGraph::consistent() const {
  std::set<int> ids;
  std::set<std::tuple<std::string, char, int, int>> features;
  for (const ContactRecord& r : records_) {
    if (!ids.insert(r.id).second) return false;
    const CollisionContact& c = r.geometry.contact;
    if (!features.insert({c.obstacle_id, c.type, c.vertex, c.edge}).second) return false;
    for (const std::string& body : {object_id_, c.obstacle_id}) {
      auto it = by_body_.find(body);
      if (it == by_body_.end() || std::count(it->second.begin(), it->second.end(), r.id) != 1) return false;
    }
  }
  // Nothing dangling: every attachment names a live record that involves that body.
  size_t attached = 0;
  for (const auto& [body, list] : by_body_) {
    for (int id : list) {
      const ContactRecord* r = find(id);
      if (!r) return false;
      if (body != object_id_ && body != r->geometry.contact.obstacle_id) return false;
    }
    attached += list.size();
  }
  size_t expected = 0;
  for (const ContactRecord& r : records_) expected += (r.geometry.contact.obstacle_id == object_id_) ? 1 : 2;
  return attached == expected;
}

std::vector<CollisionContact> ContactGraph::collisionContacts() const {
  std::vector<CollisionContact> out;
  out.reserve(records_.size());
  for (const ContactRecord& r : records_) out.push_back(r.geometry.contact);
  return out;
}

} // namespace lcnp
