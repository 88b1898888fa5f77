// Car kinematics with exact arc integration and the collision-stop rule of §4.3.1.
#include "core/car/car_model.h"

#include <algorithm>
#include <cmath>

namespace lcnp {

double CarParams::minTurnRadius() const { return wheelbase / std::tan(phi_max); }

std::vector<CarAction> carActions(const CarParams& car) {
  std::vector<CarAction> a;
  for (double v : {car.v_max, -car.v_max})
    for (double phi : {car.phi_max, 0.0, -car.phi_max}) a.push_back({v, phi});
  return a;
}

Pose2 integrateArc(const Pose2& q, const CarAction& a, double wheelbase, double t) {
  const double s = a.v * t;  // signed arc length of the reference point
  const double kappa = std::tan(a.phi) / wheelbase;
  if (std::abs(kappa * s) < 1e-12) {
    return {q.x + s * std::cos(q.theta), q.y + s * std::sin(q.theta), q.theta};
  }
  const double th = q.theta + kappa * s;
  return {q.x + (std::sin(th) - std::sin(q.theta)) / kappa, q.y - (std::cos(th) - std::cos(q.theta)) / kappa, th};
}

ArcStepper::ArcStepper(const Pose2& q, const CarAction& a, double wheelbase, double dt)
    : pose(q), c(std::cos(q.theta)), s(std::sin(q.theta)) {
  const double len = a.v * dt, kappa = std::tan(a.phi) / wheelbase;
  dth_ = kappa * len;
  cd_ = std::cos(dth_);
  sd_ = std::sin(dth_);
  if (std::abs(dth_) < 1e-9) {
    fx_ = len;
    fy_ = 0.5 * len * dth_;
  } else {
    const double h = std::sin(0.5 * dth_);
    fx_ = sd_ / kappa;
    fy_ = 2 * h * h / kappa;  // (1 − cos dθ) / κ without the cancellation
  }
}

void ArcStepper::step() {
  pose.x += c * fx_ - s * fy_;
  pose.y += s * fx_ + c * fy_;
  pose.theta += dth_;
  const double c2 = c * cd_ - s * sd_;
  s = s * cd_ + c * sd_;
  c = c2;
}

CarParams grownCar(const CarParams& car, double margin) {
  CarParams g = car;
  g.length += 2 * margin;
  g.width += 2 * margin;
  g.rear_overhang += margin;
  return g;
}

Polygon carPolygon(const CarParams& car) {
  const double x0 = -car.rear_overhang, x1 = car.length - car.rear_overhang, h = 0.5 * car.width;
  return Polygon{{{x0, -h}, {x1, -h}, {x1, h}, {x0, h}}, {}};
}

CarCollider::CarCollider(const CarParams& car, std::vector<Polygon> obstacles, const Box2& workspace, double check_step)
    : car_(car), body_(carPolygon(car)), obstacles_(std::move(obstacles)), ws_(workspace), step_(check_step) {
  for (const Polygon& p : obstacles_) boxes_.push_back(bounds(p));
  reach_ = maxRadius(body_);
}

bool CarCollider::collides(const Pose2& q) const { return collides(q, std::cos(q.theta), std::sin(q.theta)); }

bool CarCollider::collides(const Pose2& q, double c, double s) const {
  ++checks_;
  thread_local Polygon placed;  // reused: called thousands of times per plan, by ours and by OMPL
  placed.outer.clear();
  placed.holes.clear();
  Box2 b{1e300, 1e300, -1e300, -1e300};
  for (Vec2 v : body_.outer) {
    Vec2 w = Vec2{q.x, q.y} + rotate(v, c, s);
    if (!ws_.contains(w)) return true;  // leaves the workspace
    placed.outer.push_back(w);
    b.xmin = std::min(b.xmin, w.x); b.xmax = std::max(b.xmax, w.x);
    b.ymin = std::min(b.ymin, w.y); b.ymax = std::max(b.ymax, w.y);
  }
  for (size_t i = 0; i < obstacles_.size(); ++i) {
    const Box2& o = boxes_[i];
    if (o.xmax < b.xmin || b.xmax < o.xmin || o.ymax < b.ymin || b.ymax < o.ymin) continue;
    if (polygonsOverlap(placed, obstacles_[i])) return true;
  }
  return false;
}

int CarCollider::samplesFor(const CarAction& a, double t) const {
  const double s = std::abs(a.v * t);
  const double kappa = std::abs(std::tan(a.phi) / car_.wheelbase);
  // a body corner at distance ≤ reach from the reference point travels at most s·(1 + κ·reach)
  const double corner = s * (1.0 + kappa * reach_);
  return std::max(1, int(std::ceil(corner / step_)));
}

CarMotion CarCollider::move(const Pose2& q, const CarAction& a, double t) const {
  CarMotion m{q, false, 0.0};
  if (collides(q)) {
    m.collided = true;
    return m;
  }
  const int n = samplesFor(a, t);
  double free_t = 0;
  for (int i = 1; i <= n; ++i) {
    const double ti = t * i / n;
    if (collides(integrateArc(q, a, car_.wheelbase, ti))) {
      // bisect between the last free sample and the first colliding one
      double lo = free_t, hi = ti;
      for (int it = 0; it < 8; ++it) {
        const double mid = 0.5 * (lo + hi);
        (collides(integrateArc(q, a, car_.wheelbase, mid)) ? hi : lo) = mid;
      }
      m.end = integrateArc(q, a, car_.wheelbase, lo);
      m.collided = true;
      m.time = lo;
      return m;
    }
    free_t = ti;
  }
  m.end = integrateArc(q, a, car_.wheelbase, t);
  m.time = t;
  return m;
}

bool CarCollider::motionFree(const Pose2& q, const CarAction& a, double t) const {
  const int n = samplesFor(a, t);
  // the end first: most colliding motions are caught by it alone
  if (collides(integrateArc(q, a, car_.wheelbase, t))) return false;
  ArcStepper st(q, a, car_.wheelbase, t / n);
  for (int i = 0; i < n; ++i, st.step())
    if (collides(st.pose, st.c, st.s)) return false;
  return true;
}

} // namespace lcnp
