// The Session's guard on impossible tasks: a start or goal inside an obstacle refuses plan, step and
// run until accept_snap (session_edit.cpp) moves it to the pose the planner would snap it to, or the
// user moves it.
#include "core/session/command.h"
#include "core/session/pose_check.h"
#include "core/session/session_state.h"

namespace lcnp {

void Session::refuseBlockedPose(const char* what) const {
  const State& s = *st_;
  if (!s.scene || s.object.polygon.outer.empty()) return;
  refuseBlocked(checkPoses(*s.scene, s.object.polygon, s.task, s.grid.get(), s.accepted), what);
}

} // namespace lcnp
