#include "core/view/triangulate.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lcnp {
namespace {

// strictly inside triangle abc (CCW), with a tolerance so points on an edge do not block an ear
bool strictlyInside(Vec2 p, Vec2 a, Vec2 b, Vec2 c) {
  const double eps = 1e-14;
  return cross(b - a, p - a) > eps && cross(c - b, p - b) > eps && cross(a - c, p - c) > eps;
}

bool sameVertex(Vec2 a, Vec2 b) { return a.x == b.x && a.y == b.y; }

// does segment pq cross any edge of the loop other than those touching p or q?
bool crossesLoop(Vec2 p, Vec2 q, const Loop& loop) {
  for (size_t i = 0; i < loop.size(); ++i) {
    Vec2 a = loop[i], b = loop[(i + 1) % loop.size()];
    if (sameVertex(a, p) || sameVertex(b, p) || sameVertex(a, q) || sameVertex(b, q)) continue;
    if (segmentsIntersect(p, q, a, b)) return true;
  }
  return false;
}

// splice a CW hole into the CCW outer loop through a bridge from the hole's rightmost vertex to the
// nearest outer vertex that sees it without crossing anything
void bridgeHole(Loop& outer, const Loop& hole, const std::vector<Loop>& others) {
  size_t hi = 0;
  for (size_t i = 1; i < hole.size(); ++i)
    if (hole[i].x > hole[hi].x) hi = i;
  Vec2 h = hole[hi];
  size_t best = outer.size();
  double bestD = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < outer.size(); ++i) {
    double d = norm2(outer[i] - h);
    if (d >= bestD) continue;
    if (crossesLoop(h, outer[i], outer) || crossesLoop(h, outer[i], hole)) continue;
    bool blocked = false;
    for (const Loop& o : others)
      if (crossesLoop(h, outer[i], o)) { blocked = true; break; }
    if (blocked) continue;
    best = i;
    bestD = d;
  }
  if (best == outer.size()) {  // nothing visible (bad input): nearest vertex anyway
    for (size_t i = 0; i < outer.size(); ++i)
      if (norm2(outer[i] - h) < bestD) { bestD = norm2(outer[i] - h); best = i; }
  }
  Loop merged;
  merged.reserve(outer.size() + hole.size() + 2);
  for (size_t i = 0; i <= best; ++i) merged.push_back(outer[i]);
  for (size_t n = 0; n <= hole.size(); ++n) merged.push_back(hole[(hi + n) % hole.size()]);
  for (size_t i = best; i < outer.size(); ++i) merged.push_back(outer[i]);
  outer.swap(merged);
}

void earClip(Loop v, std::vector<Triangle2>& out) {
  while (v.size() > 3) {
    const size_t n = v.size();
    bool clipped = false;
    for (size_t i = 0; i < n; ++i) {
      Vec2 a = v[(i + n - 1) % n], b = v[i], c = v[(i + 1) % n];
      if (cross(b - a, c - b) <= 0) continue;  // reflex or flat
      bool empty = true;
      for (size_t j = 0; j < n; ++j) {
        Vec2 p = v[j];
        if (sameVertex(p, a) || sameVertex(p, b) || sameVertex(p, c)) continue;
        if (strictlyInside(p, a, b, c)) { empty = false; break; }
      }
      if (!empty) continue;
      out.push_back({a, b, c});
      v.erase(v.begin() + long(i));
      clipped = true;
      break;
    }
    if (!clipped) {
      // drop flat vertices first; if none, the loop is not simple: fan what remains
      bool dropped = false;
      for (size_t i = 0; i < v.size() && v.size() > 3; ++i) {
        Vec2 a = v[(i + v.size() - 1) % v.size()], b = v[i], c = v[(i + 1) % v.size()];
        if (std::abs(cross(b - a, c - b)) <= 1e-18) { v.erase(v.begin() + long(i)); dropped = true; break; }
      }
      if (dropped) continue;
      for (size_t i = 1; i + 1 < v.size(); ++i)
        if (cross(v[i] - v[0], v[i + 1] - v[0]) > 0) out.push_back({v[0], v[i], v[i + 1]});
      return;
    }
  }
  if (v.size() == 3 && cross(v[1] - v[0], v[2] - v[0]) > 0) out.push_back({v[0], v[1], v[2]});
}

} // namespace

std::vector<Triangle2> triangulate(const Polygon& input) {
  std::vector<Triangle2> out;
  if (input.outer.size() < 3) return out;
  Polygon p = input;
  normalizeOrientation(p);
  Loop outer = p.outer;
  std::vector<Loop> holes;
  for (const Loop& h : p.holes)
    if (h.size() >= 3) holes.push_back(h);
  // rightmost holes first, so later bridges see the earlier ones as part of the outer loop
  std::sort(holes.begin(), holes.end(), [](const Loop& a, const Loop& b) {
    return bounds(a).xmax > bounds(b).xmax;
  });
  for (size_t i = 0; i < holes.size(); ++i) {
    std::vector<Loop> rest(holes.begin() + long(i) + 1, holes.end());
    bridgeHole(outer, holes[i], rest);
  }
  earClip(std::move(outer), out);
  return out;
}

} // namespace lcnp
