#pragma once
// Shapes and random scenes shared by the collision and contact-response tests.
#include "core/geom/polygon.h"
#include "core/push/collide.h"
#include "core/push/screw.h"
#include "core/scene/scene.h"

#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace lcnp::testing_collide {

inline Loop boxLoop(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}
inline Polygon square(double side) {
  double h = 0.5 * side;
  return Polygon{boxLoop(-h, -h, h, h), {}};
}
inline Obstacle boxObstacle(const std::string& id, double x0, double y0, double x1, double y1) {
  Obstacle o;
  o.id = id;
  o.polygon.outer = boxLoop(x0, y0, x1, y1);
  return o;
}

/// A random star-shaped polygon (often non-convex) with `n` vertices, radii in [rmin, rmax], CCW.
inline Loop randomStar(std::mt19937_64& rng, int n, double rmin, double rmax, Vec2 centre = {}) {
  std::uniform_real_distribution<double> ur(rmin, rmax), ua(0.15, 1.0);
  std::vector<double> gaps(n);
  double sum = 0;
  for (double& g : gaps) sum += (g = ua(rng));
  Loop l;
  double a = std::uniform_real_distribution<double>(0, kTwoPi)(rng);
  for (int i = 0; i < n; ++i) {
    l.push_back(centre + ur(rng) * Vec2{std::cos(a), std::sin(a)});
    a += kTwoPi * gaps[i] / sum;
  }
  return l;
}

/// A random object (centred on its centroid) with 3–8 vertices and radius up to ~5 cm.
inline Polygon randomObject(std::mt19937_64& rng) {
  int n = std::uniform_int_distribution<int>(3, 8)(rng);
  Polygon p{randomStar(rng, n, 0.015, 0.05), {}};
  return centredOnCentroid(p);
}

/// A random motion: a translation (1 in 5) or a rotation of up to ±1.2 rad about a centre near or far.
inline ScrewMotion randomScrew(std::mt19937_64& rng, Vec2 near) {
  std::uniform_real_distribution<double> u(-1, 1);
  if (std::uniform_int_distribution<int>(0, 4)(rng) == 0) return screwTranslation(Vec2{0.25 * u(rng), 0.25 * u(rng)});
  double reach = std::pow(10.0, std::uniform_real_distribution<double>(-2.5, 0.3)(rng));
  Vec2 c = near + reach * Vec2{u(rng), u(rng)};
  double dth = 1.2 * u(rng) * (reach > 0.3 ? 0.1 : 1.0);
  return screwAbout(c, dth);
}

} // namespace lcnp::testing_collide
