#pragma once
// Random test polygons shared by the cspace unit tests and the CGAL oracle: star-shaped polygons
// (convex or not) and rectangles with rectangular holes.
#include "core/geom/polygon.h"

#include <algorithm>
#include <cmath>
#include <random>

namespace lcnp::testpoly {

/// Star-shaped polygon about c: n vertices at sorted random angles, radii in [rmin, rmax] (rmin = rmax
/// gives a convex polygon inscribed in a circle). CCW.
inline Polygon randomStar(std::mt19937& rng, Vec2 c, int n, double rmin, double rmax) {
  std::uniform_real_distribution<double> ua(0, kTwoPi), ur(rmin, rmax);
  std::vector<double> angles(static_cast<size_t>(n), 0.0);
  // Resample until no angular gap reaches 0.8π, so the polygon is simple and contains c.
  for (bool ok = false; !ok;) {
    for (double& a : angles) a = ua(rng);
    std::sort(angles.begin(), angles.end());
    ok = angles.front() + kTwoPi - angles.back() < 0.8 * kPi;
    for (size_t i = 1; i < angles.size(); ++i) ok = ok && angles[i] - angles[i - 1] < 0.8 * kPi && angles[i] - angles[i - 1] > 1e-3;
  }
  Polygon p;
  for (double a : angles) {
    double r = ur(rng);
    p.outer.push_back({c.x + r * std::cos(a), c.y + r * std::sin(a)});
  }
  return p;
}

/// Convex polygon: the hull of random points in a disc.
inline Polygon randomConvex(std::mt19937& rng, Vec2 c, int n, double r) {
  std::uniform_real_distribution<double> u(-r, r);
  std::vector<Vec2> pts;
  while (int(pts.size()) < n) {
    Vec2 q{u(rng), u(rng)};
    if (norm(q) <= r) pts.push_back(c + q);
  }
  Polygon p;
  p.outer = convexHull(pts);
  return p;
}

/// A w×h rectangle centred at c with k rectangular holes on a row (non-overlapping), holes CW.
inline Polygon randomFrame(std::mt19937& rng, Vec2 c, double w, double h, int k) {
  std::uniform_real_distribution<double> u(0.15, 0.85);
  Polygon p;
  p.outer = {{c.x - w / 2, c.y - h / 2}, {c.x + w / 2, c.y - h / 2}, {c.x + w / 2, c.y + h / 2}, {c.x - w / 2, c.y + h / 2}};
  const double cellw = w / k;
  for (int i = 0; i < k; ++i) {
    double x0 = c.x - w / 2 + i * cellw;
    double hw = cellw * 0.8 * u(rng), hh = h * 0.8 * u(rng);
    double cx = x0 + cellw / 2, cy = c.y + (u(rng) - 0.5) * (h - hh) * 0.8;
    p.holes.push_back({{cx - hw / 2, cy - hh / 2}, {cx - hw / 2, cy + hh / 2}, {cx + hw / 2, cy + hh / 2}, {cx + hw / 2, cy - hh / 2}});
  }
  return p;
}

/// The 6-vertex L of arms a × (3a), centred on its area centroid.
inline Polygon lShape(double a) {
  Polygon p;
  p.outer = {{0, 0}, {3 * a, 0}, {3 * a, a}, {a, a}, {a, 3 * a}, {0, 3 * a}};
  return centredOnCentroid(p);
}

}  // namespace lcnp::testpoly
