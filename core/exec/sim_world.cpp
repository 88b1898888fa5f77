#include "core/exec/world.h"
#include "core/geom/polygon.h"

#include <cmath>

namespace lcnp {

SimWorld::SimWorld(PushSimulator sim, const Pose2& start, const SimWorldConfig& cfg)
    : sim_(std::move(sim)), pose_(start), cfg_(cfg), rng_(cfg.seed) {}

Pose2 SimWorld::sense() {
  Pose2 z = pose_;
  if (!cfg_.sensing_noise) return z;
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double ex, ey;
  do { ex = u(rng_); ey = u(rng_); } while (ex * ex + ey * ey > 1.0);  // uniform in the unit disc
  z.x += cfg_.errors.position * ex;
  z.y += cfg_.errors.position * ey;
  z.theta = wrapTwoPi(z.theta + cfg_.errors.theta * u(rng_));
  return z;
}

std::optional<std::string> SimWorld::refuses(const PushAction& push) const {
  for (const Polygon& o : cfg_.obstacles)
    if (pointInPolygon(o, push.start)) return std::string("the pusher would start inside an obstacle");
  return std::nullopt;
}

PushResult SimWorld::act(const PushAction& push) {
  PushAction a = push;
  if (cfg_.control_noise && cfg_.errors.push_direction > 0) {
    std::uniform_real_distribution<double> u(-cfg_.errors.push_direction, cfg_.errors.push_direction);
    a.delta = rotate(a.delta, u(rng_));
  }
  last_ = a;
  PushResult r = sim_(pose_, a);
  pose_ = r.after;
  pose_.theta = wrapTwoPi(pose_.theta);
  return r;
}

} // namespace lcnp
