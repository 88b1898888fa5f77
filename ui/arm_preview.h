#pragma once
// Under the Sim there is no arm: the arm panel can still show how the Puma would execute the chosen
// push (core/arm planPush with the default rig geometry), as a status JSON in the rig's format
// ({"kind": "preview", "arm": {"frames", "tool", "waypoints", …}}) so one drawing serves both.
#include "core/push/push.h"
#include "core/scene/scene.h"

#include <nlohmann/json.hpp>

namespace lcnp::ui {

/// The arm at the end of the push's descent ("down"), its four waypoints (pusher tip, arm base frame)
/// and the plan's verdict ("ok", "reason"). `object` is the pushed object at its current pose.
nlohmann::json armPreviewStatus(const PushAction& push, const Scene& scene, const Polygon& object);

} // namespace lcnp::ui
