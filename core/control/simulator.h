#pragma once
// The simulator as the controllers and SimWorld see it: one finite push of the object from a pose.
// Production code wraps simulatePush (makePushSimulator); tests may pass any function.
#include "core/push/push.h"

#include <cstdint>
#include <functional>

namespace lcnp {

using PushSimulator = std::function<PushResult(const Pose2& pose, const PushAction& action)>;

/// simulatePush on `env` with `params`; the support draws (Random3) use its own generator seeded here.
PushSimulator makePushSimulator(PushEnvironment env, PushParams params, uint64_t seed);

} // namespace lcnp
