#pragma once
// Is the task's start or goal free? The object placed there must not overlap an obstacle (touching
// counts, as core/scene collidingObstacles); when its cell is occupied, the pose the planner would
// snap it to is the grid's own nearest free cell (OccupancyGrid::nearestFree, as planPath uses).
// The Session refuses plan, step and run while a pose is blocked and not accepted (accept_snap).
#include "core/cspace/grid.h"
#include "core/scene/scene.h"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace lcnp {

struct PoseCheck {
  std::string which;                   // "start" or "goal"
  Pose2 pose;
  std::vector<std::string> obstacles;  // the obstacles the object overlaps there (empty: free)
  std::optional<Pose2> snapped;        // the planner's pose (its cell occupied and a C-space there)
  bool accepted = false;               // the user took this pose as it is (accept_snap)
  bool free() const { return obstacles.empty(); }
  bool blocked() const { return !free() && !accepted; }
};

/// The start and goal of `task`, in that order. `grid` may be null (no C-space yet: no snap).
/// `accepted` holds the start and goal poses accept_snap settled on (a moved pose no longer matches).
std::vector<PoseCheck> checkPoses(const Scene& scene, const Polygon& object, const Task& task, const OccupancyGrid* grid,
                                  const std::optional<Pose2> (&accepted)[2]);

/// Throws BlockedPoseError (core/session/command.h) at /task/<which> for the first blocked pose.
void refuseBlocked(const std::vector<PoseCheck>& checks, const std::string& what);

/// {which, free, blocked, accepted, pose, obstacles, snapped (pose or null)} with angles in degrees.
nlohmann::json toJson(const PoseCheck& c);

/// "<what> refused: the goal pose (x y θ) is not free: the object overlaps <obstacle>; ..." naming the
/// snapped pose and accept_snap, or saying to move it when there is no snap.
std::string blockedMessage(const PoseCheck& c, const std::string& what);

} // namespace lcnp
