// Kept in its own file so code that injects a simulator does not link simulatePush.
#include "core/control/simulator.h"

#include <memory>

namespace lcnp {

PushSimulator makePushSimulator(PushEnvironment env, PushParams params, uint64_t seed) {
  auto rng = std::make_shared<std::mt19937_64>(seed);
  auto e = std::make_shared<const PushEnvironment>(std::move(env));
  return [e, params, rng](const Pose2& pose, const PushAction& action) {
    return simulatePush(*e, pose, action, params, *rng);
  };
}

} // namespace lcnp
