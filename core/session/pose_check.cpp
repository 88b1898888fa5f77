#include "core/session/pose_check.h"

#include "core/scene/scene_io.h"
#include "core/session/command.h"
#include "core/view/format.h"

#include <cstdio>

namespace lcnp {

std::vector<PoseCheck> checkPoses(const Scene& scene, const Polygon& object, const Task& task, const OccupancyGrid* grid,
                                  const std::optional<Pose2> (&accepted)[2]) {
  std::vector<PoseCheck> out;
  const Pose2 poses[2] = {task.start, task.goal};
  for (int n = 0; n < 2; ++n) {
    PoseCheck c{n == 0 ? "start" : "goal", poses[n], {}, std::nullopt, false};
    if (!object.outer.empty()) c.obstacles = collidingObstacles(scene, object, c.pose);
    const std::optional<Pose2>& a = accepted[n];
    c.accepted = !c.free() && a && a->x == c.pose.x && a->y == c.pose.y && a->theta == c.pose.theta;
    // a pose merely in an occupied cell of a coarse grid (a peg in its hole) is the planner's business
    if (!c.free() && grid)
      if (auto cell = grid->spec.cellOf(c.pose); cell && grid->occupied(*cell))
        if (auto f = grid->nearestFree(*cell)) c.snapped = grid->spec.cellCentre(*f);
    out.push_back(std::move(c));
  }
  return out;
}

void refuseBlocked(const std::vector<PoseCheck>& checks, const std::string& what) {
  for (const PoseCheck& c : checks)
    if (c.blocked()) throw BlockedPoseError("", "/task/" + c.which, blockedMessage(c, what));
}

namespace {
nlohmann::json poseJson(const Pose2& p) { return {{"x", p.x}, {"y", p.y}, {"theta_deg", radToDeg(p.theta)}}; }
std::string poseText(const Pose2& p) {
  char b[96];
  std::snprintf(b, sizeof b, "x %.3f, y %.3f, θ %s", p.x, p.y, degText(radToDeg(p.theta), 0).c_str());
  return b;
}
} // namespace

nlohmann::json toJson(const PoseCheck& c) {
  return {{"which", c.which}, {"free", c.free()}, {"blocked", c.blocked()}, {"accepted", c.accepted},
          {"pose", poseJson(c.pose)}, {"obstacles", c.obstacles},
          {"snapped", c.snapped ? poseJson(*c.snapped) : nlohmann::json()}};
}

std::string blockedMessage(const PoseCheck& c, const std::string& what) {
  std::string names;
  for (const std::string& o : c.obstacles) names += (names.empty() ? "" : ", ") + o;
  std::string m = what + " refused: the " + c.which + " pose (" + poseText(c.pose) + ") is not free: the object overlaps " +
                  names + "; ";
  if (c.snapped) return m + "the planner would snap it to " + poseText(*c.snapped) + ": accept_snap or move the " + c.which;
  return m + "move the " + c.which + " (accept_snap needs its cell occupied in a built C-space)";
}

} // namespace lcnp
