#pragma once
// What the car view draws (§4.3, docs/car.md), as plain data built from a car scene and its last
// run: the studio draws it with ImGui, the browser from its JSON (view_json.h, the drawing command).
#include "core/car/car_run.h"
#include "core/car/car_scene.h"

#include <string>
#include <vector>

namespace lcnp {

/// One stretch of the backchained path driven in one direction (a reversal starts the next).
struct CarStretch {
  std::vector<Vec2> points;  // the reference point (rear-axle midpoint)
  bool forward = true;
};

/// A car outline on the path, in the direction it is being driven there.
struct CarOutline {
  Pose2 pose;
  Polygon body;  // world frame
  bool forward = true;
};

struct CarDrawing {
  Box2 workspace;
  std::vector<Polygon> obstacles;
  std::vector<std::string> obstacle_ids;
  Pose2 start, goal;
  Polygon start_body, goal_body;
  GoalTolerance tolerance;
  // after a run (empty before one)
  std::vector<CarStretch> path;       // the backchained path split at its reversals
  std::vector<CarOutline> outlines;   // car outlines every `spacing` metres of the path and at reversals
  std::vector<Vec2> reversals;        // where v changes sign
  std::vector<Vec2> knots;            // the plan's knots (a sequence ends at each)
  std::vector<Vec2> track;            // the tracked run under noise
  std::vector<std::vector<Vec2>> replanned;  // paths planned anew where tracking stalled
  std::vector<Vec2> holonomic;        // the 2+1D grid path (ignores the car's constraint)
  std::vector<Vec2> plain;            // Fig. 4-38's plain controller on the holonomic path
};

/// +1 (forwards) or -1 (backwards) for each step poses[i] → poses[i + 1], from the displacement
/// along the heading; a step that does not move takes the previous direction.
std::vector<int> stepDirections(const std::vector<Pose2>& poses);

/// The car body at a pose (car frame polygon placed at the pose).
Polygon carBodyAt(const Polygon& car_frame_body, const Pose2& q);

/// Builds the drawing; `run` may be null (no run yet). Outlines are spaced by `spacing` metres of
/// path (0 = two thirds of the car's length).
CarDrawing drawCarScene(const CarScene& scene, const CarRunResult* run, double spacing = 0);

} // namespace lcnp
