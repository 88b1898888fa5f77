#include "core/control/actions.h"

#include <cmath>

namespace lcnp {

std::vector<PushPrimitive> makeActionSet(const Polygon& objectLocal, const ActionSetParams& p) {
  std::vector<PushPrimitive> out;
  const Loop& L = objectLocal.outer;
  const int n = int(L.size());
  if (n < 3 || p.k < 1 || p.l < 1 || p.length_levels < 1 || !(p.d > 0)) return out;
  // Orientation of the loop decides which side is outside (normally CCW: outside on the right).
  const double orient = signedArea(L) >= 0 ? 1.0 : -1.0;
  for (int e = 0; e < n; ++e) {
    Vec2 a = L[e], b = L[(e + 1) % n];
    Vec2 t = b - a;
    double len = norm(t);
    if (len <= 0) continue;
    Vec2 outward = orient * Vec2{t.y / len, -t.x / len};
    Vec2 inward = -outward;
    for (int i = 0; i < p.k; ++i) {
      Vec2 c = a + ((i + 0.5) / p.k) * t;  // equally spaced, away from the vertices
      for (int j = 0; j < p.l; ++j) {
        double ang = p.l == 1 ? 0.0 : -p.theta_max + 2.0 * p.theta_max * j / (p.l - 1);
        Vec2 dir = rotate(inward, ang);
        for (int lv = 0; lv < p.length_levels; ++lv) {
          PushPrimitive pr;
          pr.id = int(out.size());
          pr.edge = e;
          pr.point = i;
          pr.direction = j;
          pr.level = lv;
          pr.contact = c;
          pr.dir = dir;
          pr.length = p.d / double(1 << lv);
          out.push_back(pr);
        }
      }
    }
  }
  return out;
}

PushAction toTableFrame(const PushPrimitive& a, const Pose2& at, double standoff) {
  Vec2 c = transformPoint(at, a.contact);
  Vec2 u = rotate(a.dir, at.theta);
  return PushAction{c - standoff * u, (standoff + a.length) * u};
}

} // namespace lcnp
