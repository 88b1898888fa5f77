#pragma once
// Continuous collision detection of a pushed polygon against static obstacles along a screw motion
// (§4.2.3). Type B: an object vertex, moving on an arc (or segment), meets an obstacle edge. Type A: an
// obstacle vertex, moving by the inverse motion relative to the object, meets an object edge. Both are
// the arc–segment intersection of eq. 4.17; the smallest t in [0, 1] wins. Culling: a bounding circle
// per obstacle against the circle swept by the object, then per pair the distance-range (annulus) test
// and the angle-inclusion test before solving the quadratic.
//
// Vertex/edge numbering over a polygon with holes: the outer loop's vertices first, then each hole's in
// order; edge k runs from vertex k to the next vertex of the same loop.
#include "core/geom/polygon.h"
#include "core/push/push.h"
#include "core/push/screw.h"
#include "core/scene/scene.h"

#include <optional>
#include <string>
#include <vector>

namespace lcnp {

/// A polygon's loops flattened: edge k = v[k] → v[next[k]]; prev[k] is the edge ending at v[k].
/// Orientation as normalizeOrientation leaves it, so the material is always left of an edge.
struct LoopSet {
  std::vector<Vec2> v;
  std::vector<int> next, prev;
  std::vector<char> convex;  // the material corner at v[k] is convex (< π)
};
LoopSet flattenLoops(const Polygon& poly);

/// An obstacle prepared once per push: flattened loops, outward edge normals, bounding circle.
struct PreparedObstacle {
  std::string id;
  LoopSet loops;
  std::vector<Vec2> normal;  // unit outward normal (out of the obstacle material) of edge k
  Vec2 centre;               // bounding circle
  double radius = 0;
};
struct ObstacleField {
  std::vector<PreparedObstacle> obstacles;
};
ObstacleField prepareObstacles(const std::vector<Obstacle>& obstacles);

/// The pushed object prepared once: object-frame loops and normals, radius about the frame origin.
struct PreparedObject {
  LoopSet loops;
  std::vector<Vec2> normal;  // unit outward normal of edge k, object frame
  double radius = 0;         // max vertex distance from the object-frame origin
};
PreparedObject prepareObject(const Polygon& objectLocal);

/// A contact with its geometry: `normal` is a unit table-frame vector pointing out of the obstacle
/// toward the object (type B: the obstacle edge's outward normal; type A: minus the object edge's
/// outward normal). The constraint it imposes: the object point at `contact.point` must not move
/// against `normal`. `gap` is the signed clearance (≥ 0 when not penetrating).
struct ContactConstraint {
  CollisionContact contact;
  Vec2 normal;
  double gap = 0;
  int obstacle = -1;         // index into ObstacleField::obstacles
  bool corner = false;       // the point sits at an end of its edge, at a convex corner
  Vec2 corner_normal;        // for a corner: the constraint normal of the edge on the corner's other side
};

struct TimeOfContact {
  double t = 1.0;           // in [0, 1] along the motion
  ContactConstraint contact;  // at the pose reached at t
};

/// First contact along m of the object (starting at `from`) with any obstacle; nullopt if it moves
/// free. Only contacts where the moving feature enters the obstacle count: features already touching
/// at t = 0 that separate or slide tangentially (a wall slide) are not reported.
std::optional<TimeOfContact> firstContact(const PreparedObject& object, const Pose2& from,
                                          const ScrewMotion& m, const ObstacleField& field);
std::optional<TimeOfContact> firstContact(const Polygon& objectLocal, const Pose2& from,
                                          const ScrewMotion& m, const std::vector<Obstacle>& obstacles);

/// All vertex–edge pairs (both types) closer than `tolerance` at `pose` (contact records after a step).
std::vector<ContactConstraint> contactsAt(const PreparedObject& object, const Pose2& pose,
                                          const ObstacleField& field, double tolerance);
std::vector<CollisionContact> contactsAt(const Polygon& objectLocal, const Pose2& pose,
                                         const std::vector<Obstacle>& obstacles, double tolerance);

/// Re-evaluates one vertex–edge pair (as named by `which`, in obstacle `obstacle` of the field) at
/// `pose`: the contact if the vertex is still within `tolerance` of the edge, else nothing.
std::optional<ContactConstraint> evaluateContact(const PreparedObject& object, const Pose2& pose,
                                                 const ObstacleField& field, int obstacle,
                                                 const CollisionContact& which, double tolerance);

/// Does the object at `pose` overlap an obstacle by more than `tolerance` (touching does not count)?
bool penetrates(const PreparedObject& object, const Pose2& pose, const ObstacleField& field,
                double tolerance = 1e-9);
bool penetrates(const Polygon& objectLocal, const Pose2& pose, const std::vector<Obstacle>& obstacles,
                double tolerance = 1e-9);

} // namespace lcnp
