#include "core/control/geometric_rule.h"

#include <algorithm>
#include <cmath>

namespace lcnp {

namespace {

// Parameter t ≥ 0 where the ray o + t·u crosses segment ab, or a negative number when it does not.
double rayHit(Vec2 o, Vec2 u, Vec2 a, Vec2 b) {
  const Vec2 e = b - a;
  const double den = cross(u, e);
  if (std::abs(den) < 1e-15) return -1;
  const double t = cross(a - o, e) / den, s = cross(a - o, u) / den;
  return s >= 0 && s <= 1 && t >= 0 ? t : -1;
}

} // namespace

int farthestRayCrossing(const Loop& l, Vec2 dir, double* t) {
  int best = -1;
  double far = -1;
  for (size_t i = 0; i < l.size(); ++i) {
    const double h = rayHit({0, 0}, dir, l[i], l[(i + 1) % l.size()]);
    if (h > far) far = h, best = int(i);
  }
  if (t) *t = far;
  return best;
}

std::optional<PushAction> geometricRulePush(const Polygon& objectLocal, const Pose2& at, const Pose2& target,
                                            const GeometricRuleParams& p) {
  const Loop& l = objectLocal.outer;
  const size_t n = l.size();
  if (n < 3) return std::nullopt;
  // The wanted motion in the object frame (O = the centroid, the frame's origin).
  Vec2 want = rotate(Vec2{target.x - at.x, target.y - at.y}, -at.theta);
  const double dtheta = wrapPi(target.theta - at.theta);
  const double dist = norm(want);
  if (dist < 1e-3 && std::abs(dtheta) < degToRad(1.0)) return std::nullopt;
  const double r = maxRadius(objectLocal);
  // Rotation alone: push sideways at the far end of the object (a translation of a fraction of it).
  if (dist < 0.25 * std::abs(dtheta) * r) want = Vec2{0, dtheta > 0 ? 1.0 : -1.0};
  const Vec2 u = normalized(want);
  // The edge with the farthest crossing of the ray from O opposite to the translation.
  const int best = farthestRayCrossing(l, -1.0 * u);
  if (best < 0) return std::nullopt;
  // The turn wanted, as a moment arm: cross(p, u) > 0 turns counter-clockwise (Mason's rule).
  const double arm = std::clamp(dtheta * r / std::max(dist, 0.5 * r * std::abs(dtheta) + 1e-9), -1.0, 1.0) * 0.5 * r;
  for (int k : {0, -1, 1}) {  // the edge, then its neighbours
    const size_t i = size_t((best + k + int(n)) % int(n));
    const Vec2 a = l[i], b = l[(i + 1) % n];
    const Vec2 normal_out = normalized(Vec2{(b - a).y, -(b - a).x});  // outward for a CCW loop
    if (dot(normal_out, u) >= 0) continue;                              // the push would not go into the edge
    // The point of the edge whose arm is nearest the wanted one (arm is linear along the edge).
    const double ca = cross(a, u), cb = cross(b, u);
    double s = std::abs(cb - ca) > 1e-12 ? (arm - ca) / (cb - ca) : 0.5;
    s = std::clamp(s, 0.1, 0.9);  // keep off the vertices
    const double got = ca + s * (cb - ca);
    if (std::abs(dtheta) > degToRad(2.0) && got * dtheta < 0 && k != 1) continue;  // turns the wrong way: next edge
    const Vec2 c = a + s * (b - a);
    const Vec2 start = transformPoint(at, c - p.standoff * u);
    const Vec2 dir = rotate(u, at.theta);
    const double len = p.standoff + std::min(p.d, std::max(dist, 0.5 * r * std::abs(dtheta)) + 0.002);
    return PushAction{start, len * dir};
  }
  return std::nullopt;
}

} // namespace lcnp
