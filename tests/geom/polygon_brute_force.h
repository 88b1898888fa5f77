#pragma once
// The polygon validity checks as they were before the sweep (O(n²): every pair of edges), kept as
// the oracle the sweep is tested against (tests/geom) and as the "before" of bench_polygon.
#include "core/geom/polygon.h"

#include <cmath>
#include <optional>
#include <string>

namespace lcnp::brute {

inline int orientSign(Vec2 a, Vec2 b, Vec2 c) {
  double v = cross(b - a, c - a);
  return (v > 0) - (v < 0);
}

inline std::optional<std::string> loopProblem(const Loop& loop) {
  const size_t n = loop.size();
  if (n < 3) return "a loop needs at least 3 vertices, got " + std::to_string(n);
  for (size_t i = 0; i < n; ++i)
    if (!std::isfinite(loop[i].x) || !std::isfinite(loop[i].y))
      return "vertex " + std::to_string(i) + " is not a finite number";
  for (size_t i = 0; i < n; ++i)
    if (norm(loop[(i + 1) % n] - loop[i]) <= 1e-12)
      return "vertices " + std::to_string(i) + " and " + std::to_string((i + 1) % n) + " coincide";
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 1; j < n; ++j) {
      bool adjacent = (j == i + 1) || (i == 0 && j == n - 1);
      Vec2 a = loop[i], b = loop[(i + 1) % n], c = loop[j], d = loop[(j + 1) % n];
      if (adjacent) {
        Vec2 shared = (j == i + 1) ? b : a;
        Vec2 p = (j == i + 1) ? a : b, q = (j == i + 1) ? d : c;
        if (orientSign(p, shared, q) == 0 && dot(p - shared, q - shared) > 0)
          return "edges " + std::to_string(i) + " and " + std::to_string(j) + " overlap";
        continue;
      }
      if (segmentsIntersect(a, b, c, d))
        return "the loop intersects itself (edges " + std::to_string(i) + " and " + std::to_string(j) + " meet)";
    }
  }
  if (std::abs(signedArea(loop)) <= 1e-14) return "the loop has zero area";
  return std::nullopt;
}

inline bool loopsCross(const Loop& p, const Loop& q) {
  for (size_t i = 0; i < p.size(); ++i)
    for (size_t j = 0; j < q.size(); ++j)
      if (segmentsIntersect(p[i], p[(i + 1) % p.size()], q[j], q[(j + 1) % q.size()])) return true;
  return false;
}

inline std::optional<std::string> polygonProblem(const Polygon& poly) {
  if (auto r = brute::loopProblem(poly.outer)) return "outer loop: " + *r;
  for (size_t h = 0; h < poly.holes.size(); ++h) {
    const std::string tag = "hole " + std::to_string(h) + ": ";
    if (auto r = brute::loopProblem(poly.holes[h])) return tag + *r;
    if (brute::loopsCross(poly.outer, poly.holes[h])) return tag + "crosses or touches the outer loop";
    for (Vec2 v : poly.holes[h])
      if (!pointInLoop(poly.outer, v)) return tag + "lies outside the outer loop";
    for (size_t g = 0; g < h; ++g) {
      if (brute::loopsCross(poly.holes[g], poly.holes[h]) || pointInLoop(poly.holes[g], poly.holes[h][0]) ||
          pointInLoop(poly.holes[h], poly.holes[g][0]))
        return tag + "overlaps hole " + std::to_string(g);
    }
  }
  return std::nullopt;
}

/// A simple polygon of n vertices: a star around the origin (angles sorted, radii jittered).
template <class Rng>
Loop starPolygon(size_t n, Rng& rng, double r0 = 1.0) {
  Loop l(n);
  for (size_t i = 0; i < n; ++i) {
    const double a = 2 * kPi * (double(i) + 0.5 * (double(rng() % 1000) / 1000.0)) / double(n);
    const double r = r0 * (0.6 + 0.4 * double(rng() % 1000) / 1000.0);
    l[i] = {r * std::cos(a), r * std::sin(a)};
  }
  return l;
}

} // namespace lcnp::brute
