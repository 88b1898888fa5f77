// OMPL's Reeds–Shepp words turned into car pieces (v = ±v_max, φ = ±φ_max or 0).
#include "core/car/reeds_shepp.h"

#include <cmath>
#include <memory>

#ifdef LCNP_HAVE_OMPL
#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#endif

namespace lcnp {

#ifdef LCNP_HAVE_OMPL
bool reedsSheppAvailable() { return true; }

std::optional<ReedsSheppPath> reedsSheppPath(const CarParams& car, const Pose2& a, const Pose2& b) {
  namespace ob = ompl::base;
  const double r = car.minTurnRadius();
  // one space per thread: the words depend on the radius only, the bounds are not used by reedsShepp()
  thread_local std::shared_ptr<ob::ReedsSheppStateSpace> space;
  thread_local double space_r = -1;
  if (!space || space_r != r) {
    space = std::make_shared<ob::ReedsSheppStateSpace>(r);
    ob::RealVectorBounds bounds(2);
    bounds.setLow(-1e6);
    bounds.setHigh(1e6);
    space->setBounds(bounds);
    space_r = r;
  }
  // two states per thread, kept with the space: planners ask for hundreds of shots per plan
  thread_local std::unique_ptr<ob::ScopedState<ob::SE2StateSpace>> s1, s2;
  if (!s1 || s1->getSpace() != space) {
    s1 = std::make_unique<ob::ScopedState<ob::SE2StateSpace>>(space);
    s2 = std::make_unique<ob::ScopedState<ob::SE2StateSpace>>(space);
  }
  (*s1)->setXY(a.x, a.y);
  (*s1)->setYaw(wrapPi(a.theta));
  (*s2)->setXY(b.x, b.y);
  (*s2)->setYaw(wrapPi(b.theta));
  const ob::ReedsSheppStateSpace::ReedsSheppPath w = space->reedsShepp(s1->get(), s2->get());
  ReedsSheppPath out;
  int last = 0;
  for (int i = 0; i < 5; ++i) {
    const auto type = w.type_[i];
    const double len = w.length_[i] * r;  // OMPL's lengths are in radii, signed by driving direction
    if (type == ob::ReedsSheppStateSpace::RS_NOP || std::abs(len) < 1e-12) continue;
    const double phi = type == ob::ReedsSheppStateSpace::RS_LEFT ? car.phi_max
                       : type == ob::ReedsSheppStateSpace::RS_RIGHT ? -car.phi_max
                                                                    : 0.0;
    const int dir = len > 0 ? 1 : -1;
    out.pieces.push_back({CarAction{dir * car.v_max, phi}, std::abs(len) / car.v_max});
    out.length += std::abs(len);
    if (dir < 0) out.backward_length += std::abs(len);
    if (last && dir != last) ++out.cusps;
    last = dir;
  }
  const Pose2 end = drivePieces(car, a, out.pieces);
  if (std::hypot(end.x - b.x, end.y - b.y) > 1e-6 * std::max(1.0, r) || std::abs(wrapPi(end.theta - b.theta)) > 1e-6)
    return std::nullopt;
  return out;
}
#else
bool reedsSheppAvailable() { return false; }
std::optional<ReedsSheppPath> reedsSheppPath(const CarParams&, const Pose2&, const Pose2&) { return std::nullopt; }
#endif

} // namespace lcnp
