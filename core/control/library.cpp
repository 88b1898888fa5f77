#include "core/control/library.h"

#include <chrono>
#include <cmath>

namespace lcnp {

ControllerLibrary::ControllerLibrary(const Polygon& objectLocal, const ControllerParams& params,
                                     PushSimulator with_obstacles, PushSimulator free_space)
    : params_(params), object_(objectLocal), d_max_(maxRadius(objectLocal)), actions_(makeActionSet(objectLocal, params.actions)),
      with_obstacles_(std::move(with_obstacles)), free_space_(std::move(free_space)) {}

LocalController ControllerLibrary::build(uint8_t context, const Pose2& at, const PushSimulator& sim) const {
  auto t0 = std::chrono::steady_clock::now();
  LocalController c;
  c.context = context;
  c.built_at = at;
  c.table = ForwardTable(d_max_, params_.kd_threshold);
  for (const PushPrimitive& a : actions_) {
    PushResult r = sim(at, toTableFrame(a, at, params_.actions.standoff));
    ++c.sampled;
    if (!r.contact) continue;
    Pose2 d = relative(at, r.after);
    if (std::hypot(d.x, d.y, d_max_ * d.theta) < params_.min_motion) continue;
    c.table.add(a.id, d);
  }
  c.table.finalize();
  c.build_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return c;
}

LocalController& ControllerLibrary::get(uint8_t context, const Pose2& at, bool* built) {
  context &= 63;
  auto& slot = by_context_[context];
  if (built) *built = false;
  if (!slot) {
    slot = std::make_unique<LocalController>(build(context, at, context == 0 ? free_space_ : with_obstacles_));
    slot->id = int(order_.size());
    order_.push_back(context);
    if (built) *built = true;
  }
  return *slot;
}

LocalController* ControllerLibrary::find(uint8_t context) { return by_context_[context & 63].get(); }
const LocalController* ControllerLibrary::find(uint8_t context) const { return by_context_[context & 63].get(); }

} // namespace lcnp
