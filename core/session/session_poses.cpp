// The Session's guard on impossible tasks: a start or goal inside an obstacle refuses plan, step and
// run until accept_snap moves it to the pose the planner would snap it to, or the user moves it.
#include "core/session/command.h"
#include "core/session/pose_check.h"
#include "core/session/session_state.h"

namespace lcnp {

void Session::refuseBlockedPose(const char* what) const {
  const State& s = *st_;
  if (!s.scene || s.object.polygon.outer.empty()) return;
  refuseBlocked(checkPoses(*s.scene, s.object.polygon, s.task, s.grid.get(), s.accepted), what);
}

nlohmann::json Session::doAcceptSnap() {
  requirePushDomain("accepting a snapped pose");
  State& s = *st_;
  if (!s.scene) throw InputError("", "", "no scene loaded");
  doBuildCSpace();  // the snapped pose is the C-space's nearest free cell
  nlohmann::json moved = nlohmann::json::array();
  for (const PoseCheck& c : checkPoses(*s.scene, s.object.polygon, s.task, s.grid.get(), s.accepted)) {
    if (!c.blocked()) continue;
    if (!c.snapped) throw InputError("", "/task/" + c.which, blockedMessage(c, "accept_snap"));
    const int n = c.which == "start" ? 0 : 1;
    (n == 0 ? s.task.start : s.task.goal) = *c.snapped;
    s.accepted[n] = *c.snapped;  // taken as it is even if the object there still touches the obstacle
    moved.push_back(toJson(c));
  }
  if (!moved.empty()) invalidate(false, false);
  publish(SessionStatus::Idle);
  return {{"ok", true}, {"moved", moved}};
}

} // namespace lcnp
