#pragma once
// Local controllers for the car. trackPlan is LCNP's controller with action histories (§4.3.1): at
// each step it inverts the k–δ table for the motion to the next knot of the nominal path and
// executes the whole sequence it returns, under control noise. runPlainController is the
// "simple-minded" controller of Fig. 4-38: one action at a time from the k = 1 table, inverted for the
// motion to the next waypoint of a holonomic path; sideways motions make it thrash back and forth.
#include "core/car/car_scene.h"
#include "core/car/sequences.h"
#include "core/util/cancel.h"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace lcnp {

/// Control error, drawn independently for every executed action.
struct ControlNoise {
  double steer = degToRad(3.0);  // steering angle error, uniform in ±steer (radians)
  double distance = 0.1;         // duration error, uniform in ±distance × δ
  double heading = degToRad(1.0);  // heading slip added after each action, uniform in ±heading
};

struct TrackOptions {
  ControlNoise noise;
  uint64_t seed = 1;
  int max_steps = 200;  // sequences (trackPlan) or actions (runPlainController) before giving up
  double advance_distance = 0.6;  // metric distance (m, θ scaled by R_min) within which a knot counts as reached
  double margin = 0.05;           // trackPlan: clearance asked of the nominal motion of a chosen sequence, metres
  /// trackPlan: plans a new nominal path from the pose where tracking stalled (its tracking knots,
  /// back() = the goal, and its dense poses); false = no path. Unset: no re-planning.
  std::function<bool(const Pose2& from, std::vector<Pose2>& knots, std::vector<Pose2>& dense)> replan;
  int max_replans = 3;
  /// Tracking has stalled when this many sequences in a row neither reach a knot nor bring the car
  /// nearer the one it aims at (or when no sequence brings it nearer at all).
  int stall_steps = 12;
  CancelToken cancel;  // polled per step; a cancelled run ends with reason "cancelled"
};

struct TrackResult {
  bool success = false;
  std::string reason;           // why not (empty on success)
  std::vector<Pose2> poses;     // start, then the pose after every executed action
  std::vector<int> actions;     // executed action indices (into table.actions)
  int steps = 0;                // table inversions made
  int replans = 0;              // new nominal paths planned where tracking stalled
  std::vector<std::vector<Pose2>> replanned;  // their dense poses, in the order they were planned
  int reversals = 0;            // sign changes of v along the executed actions
  double length = 0;            // metres driven
  bool collided = false;        // a collision stopped the car
  double track_error = 0;       // largest distance of a tracked pose from the nominal path, metres
  double mean_track_error = 0;  // mean of the same
  double final_position_error = 0, final_theta_error = 0;  // against the goal pose
};

/// Executes one action under noise from q; a collision stops the car where it hit.
CarMotion executeNoisy(const CarCollider& col, const CarAction& a, double dt, const ControlNoise& noise, uint64_t& rng,
                       const Pose2& q);

/// Tracks a nominal path given by its knots (knots.back() = the goal) with the sequence table;
/// `dense` is the nominal path for measuring the tracking error (e.g. planPoses()). Where tracking
/// stalls (the noise has pushed the car where the path's next manoeuvre no longer fits) it asks
/// opt.replan for a new path from where the car is, up to opt.max_replans times; the tracking error
/// is then measured against the nearest of the paths followed.
TrackResult trackPlan(const CarCollider& col, const SequenceTable& table, const std::vector<Pose2>& knots,
                      const std::vector<Pose2>& dense, const Pose2& start, const Pose2& goal, const GoalTolerance& tol,
                      const TrackOptions& opt = {});

/// The plain controller on a holonomic path (waypoints from the 2+1D planner, back() = goal): one
/// action per step from `plain` (plainActionTable), the nearest outcome to the desired motion.
TrackResult runPlainController(const CarCollider& col, const SequenceTable& plain, const std::vector<Pose2>& waypoints,
                               const Pose2& start, const Pose2& goal, const GoalTolerance& tol,
                               const TrackOptions& opt = {});

/// Distance from a point to the polyline through the poses' positions.
double distanceToPath(const std::vector<Pose2>& path, Vec2 p);

} // namespace lcnp
