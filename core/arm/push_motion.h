#pragma once
// A push [x y dx dy] as the arm executes it (thesis §5.3.1): four Cartesian waypoints of the
// flange with a fixed tool orientation T_r (pusher pointing down) —
//   1. above the start at z_p + L + l_max,  2. down to z_p + L,  3. across to (x+dx, y+dy, z_p + L),
//   4. up to z_p + L + l_max —
// where z_p is the table height, L the pusher length plus a small tolerance and l_max the height of
// the tallest object; then inverse kinematics (nearest solution, one branch throughout) and joint
// trajectories for the 35 Hz controller. Everything is checked before anything moves.
#include "core/arm/ik.h"
#include "core/arm/trajectory.h"
#include "core/geom/polygon.h"

#include <array>
#include <string>
#include <vector>

namespace lcnp {

/// Where the table is for the arm, and the pusher. The table frame is the scene's: x, y on the
/// surface, z up; `table_origin` is its origin in the arm's base frame (z = table surface height).
struct RigGeometry {
  /// Default: the table surface 16.5 in (thesis §5.3.1, z_p) above the arm's mounting surface, the
  /// shoulder kPuma560ShoulderHeight above it; the 18 in workspace centred on the base x axis from
  /// 0.36 m out (the whole workspace is then reachable pointing down; nearer, joint 3 hits its stop).
  Eigen::Vector3d table_origin{0.36, -0.2286, 0.4191 - kPuma560ShoulderHeight};
  double table_yaw = 0;                  // table x axis turned about the base z axis, radians
  Box2 workspace{0, 0, 0.4572, 0.4572};  // table-frame region a push may start and end in
  double pusher_length = 0.15;           // flange (frame 6) to the pusher tip along z6, m
  double clearance = 0.005;              // the tip's height above the table while pushing (L − pusher length)
  double tallest_object = 0.0254;        // l_max when no taller object is given, m
  double pusher_radius = 0.003;          // the descent point must be this far from every object, m
  Eigen::Matrix3d tool_rotation = rpyToRotation(3.14159265358979323846, 0, 0);  // T_r: z6 pointing down
};
std::optional<std::string> rigGeometryProblem(const RigGeometry& g);

Eigen::Vector3d tableToBase(const RigGeometry& g, Vec2 p, double height_above_table);
Vec2 baseToTable(const RigGeometry& g, const Eigen::Vector3d& p);

/// The pusher tip for joints q in the table frame: (x, y, height above the table). What a rig or its
/// simulator feeds the pushing simulator as the tip moves (the model's tool transform is ignored).
Eigen::Vector3d pusherTipInTable(const PumaModel& m, const RigGeometry& g, const Joints& q);

/// An object on the table as the arm must avoid it: polygon in the table frame, height in metres.
struct TableObject {
  std::string id;
  Polygon polygon;
  double height = 0.0254;
};

struct PushWaypoint {
  std::string name;            // "above start", "down", "across", "up"
  Eigen::Isometry3d flange;    // frame 6 in the arm base frame
  Eigen::Vector3d tip;         // pusher tip in the arm base frame
};

/// The four waypoints of the push for the given l_max.
std::array<PushWaypoint, 4> pushWaypoints(const RigGeometry& g, Vec2 start, Vec2 delta, double l_max);

struct PushPlanOptions {
  Interpolation interp = Interpolation::QLQ;
  JointRates rates = pumaDefaultRates();        // what the plan uses
  JointRates rate_limits = pumaDefaultRates();  // what the controller allows; rates above are refused
  double push_speed = 0.02;      // largest pusher tip speed while pushing (quasi-static), m/s
  double max_deviation = 0.002;  // largest tip distance from the straight Cartesian moves, m
  int max_split_depth = 6;       // a move is halved at most this many times to meet max_deviation
};

struct PushPlan {
  bool ok = false;
  std::string reason;                     // why the push was refused (empty when ok)
  double l_max = 0;                       // height used for the approach
  std::array<PushWaypoint, 4> waypoints;
  std::vector<Joints> joints;             // via points; joints[0] = the current joints
  std::vector<int> move;                  // per segment: 0 transit to waypoint 1, 1 down, 2 across, 3 up
  JointTrajectory trajectory;             // one rest-to-rest segment per pair of via points
  IkBranch branch;                        // the branch the push runs on
  double max_deviation = 0;               // largest tip distance from the straight moves, m
  double min_tip_height = 0;              // lowest tip height above the table along the whole motion, m
  double peak_push_speed = 0;             // largest tip speed during the across move, m/s
  double duration() const { return trajectory.duration(); }
};

/// Plans the push from the arm's current joints. Refuses (ok = false, reason set) when the descent
/// point lies over or within pusher_radius of an object, a point leaves the workspace or the arm's
/// reach, no solution lies within the joint limits, the branch would change (a singularity), the
/// joint path strays from the straight moves, or the rates exceed the limits. IK targets frame 6:
/// the model's tool transform is ignored (the pusher is rig.pusher_length along z6).
PushPlan planPush(const PumaModel& m, const RigGeometry& g, const Joints& current, Vec2 start, Vec2 delta,
                  const std::vector<TableObject>& objects, const PushPlanOptions& opt = {});

} // namespace lcnp
