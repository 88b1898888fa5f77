#pragma once
// Under the Sim there is no arm: the studio's arm panel and the browser can still show how the Puma
// would execute a push (core/arm planPush with the default rig geometry), as a status JSON in the
// rig's format ({"kind": "preview", "arm": {"frames", "tool", "waypoints", …}}) so one drawing serves
// both. The arm_preview command (command_query.cpp) serves it.
#include "core/push/push.h"
#include "core/scene/scene.h"

#include <nlohmann/json.hpp>

namespace lcnp {

/// The arm at the end of the push's descent ("down"), its four waypoints (pusher tip, arm base frame)
/// and the plan's verdict ("ok", "reason"). `object` is the pushed object at its current pose.
nlohmann::json armPreviewStatus(const PushAction& push, const Scene& scene, const Polygon& object);

} // namespace lcnp
