#include "core/push/screw.h"

#include <algorithm>
#include <cmath>

namespace lcnp {

namespace {
// (R(φ) − I) applied to r, with the versine written as 2 sin²(φ/2) so small angles keep precision.
Vec2 rotationMinusIdentity(Vec2 r, double phi) {
  double s = std::sin(phi);
  double h = std::sin(0.5 * phi);
  double v = 2.0 * h * h;  // 1 − cos φ
  return {-v * r.x - s * r.y, s * r.x - v * r.y};
}
} // namespace

ScrewMotion screwBetween(const Pose2& from, const Pose2& to) {
  double dth = to.theta - from.theta;
  Vec2 d{to.x - from.x, to.y - from.y};
  double s = std::sin(dth);
  double h = std::sin(0.5 * dth);
  double v = 2.0 * h * h;
  double den = v * v + s * s;
  ScrewMotion m;
  if (std::fabs(dth) < kScrewMinAngle || den < 1e-30) {
    m.translation = true;
    m.shift = d;
    return m;
  }
  // eq. 4.16: the ICR relative to the starting reference point solves (I − R) c = d.
  m.translation = false;
  m.dtheta = dth;
  m.centre = Vec2{from.x, from.y} + Vec2{(d.x * v - d.y * s) / den, (d.x * s + d.y * v) / den};
  return m;
}

ScrewMotion screwAbout(Vec2 centre, double dtheta) {
  ScrewMotion m;
  m.translation = false;
  m.centre = centre;
  m.dtheta = dtheta;
  return m;
}

ScrewMotion screwTranslation(Vec2 shift) {
  ScrewMotion m;
  m.translation = true;
  m.shift = shift;
  return m;
}

ScrewMotion scaledScrew(const ScrewMotion& m, double t) {
  ScrewMotion r = m;
  if (m.translation) r.shift = t * m.shift;
  else r.dtheta = t * m.dtheta;
  return r;
}

Vec2 applyScrew(Vec2 p, const ScrewMotion& m, double t) {
  if (m.translation) return p + t * m.shift;
  return p + rotationMinusIdentity(p - m.centre, t * m.dtheta);
}

Pose2 applyScrew(const Pose2& from, const ScrewMotion& m, double t) {
  Vec2 q = applyScrew(Vec2{from.x, from.y}, m, t);
  return {q.x, q.y, from.theta + (m.translation ? 0.0 : t * m.dtheta)};
}

Vec2 screwVelocity(Vec2 p, const ScrewMotion& m, double t) {
  if (m.translation) return m.shift;
  Vec2 q = applyScrew(p, m, t);
  return m.dtheta * perpLeft(q - m.centre);
}

double screwSweep(const ScrewMotion& m, Vec2 ref, double radius) {
  if (m.translation) return std::sqrt(norm2(m.shift));
  double r = std::sqrt(norm2(ref - m.centre)) + radius;
  return std::fabs(m.dtheta) * r;  // arc length bounds the chord
}

} // namespace lcnp
