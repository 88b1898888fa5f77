#include "core/geom/polygon.h"
#include "core/geom/segment_sweep.h"

#include <algorithm>
#include <limits>

namespace lcnp {

double signedArea(const Loop& loop) {
  double a = 0;
  const size_t n = loop.size();
  for (size_t i = 0; i < n; ++i) a += cross(loop[i], loop[(i + 1) % n]);
  return 0.5 * a;
}

double area(const Polygon& poly) {
  double a = std::abs(signedArea(poly.outer));
  for (const Loop& h : poly.holes) a -= std::abs(signedArea(h));
  return a;
}

// Centroid accumulation of one loop with its sign taken as given.
static void accumulateCentroid(const Loop& loop, double sign, double& a, Vec2& c) {
  const size_t n = loop.size();
  for (size_t i = 0; i < n; ++i) {
    Vec2 p = loop[i], q = loop[(i + 1) % n];
    double w = cross(p, q) * sign;
    a += w;
    c += w * (p + q);
  }
}

Vec2 areaCentroid(const Polygon& poly) {
  double a = 0;
  Vec2 c{};
  accumulateCentroid(poly.outer, signedArea(poly.outer) >= 0 ? 1.0 : -1.0, a, c);
  for (const Loop& h : poly.holes) accumulateCentroid(h, signedArea(h) <= 0 ? 1.0 : -1.0, a, c);
  if (a == 0) return poly.outer.empty() ? Vec2{} : poly.outer[0];
  return (1.0 / (3.0 * a)) * c;
}

void normalizeOrientation(Polygon& poly) {
  if (signedArea(poly.outer) < 0) std::reverse(poly.outer.begin(), poly.outer.end());
  for (Loop& h : poly.holes)
    if (signedArea(h) > 0) std::reverse(h.begin(), h.end());
}

template <class F>
static Polygon mapVertices(const Polygon& poly, F f) {
  Polygon out;
  out.outer.reserve(poly.outer.size());
  for (Vec2 v : poly.outer) out.outer.push_back(f(v));
  out.holes.reserve(poly.holes.size());
  for (const Loop& h : poly.holes) {
    Loop l;
    l.reserve(h.size());
    for (Vec2 v : h) l.push_back(f(v));
    out.holes.push_back(std::move(l));
  }
  return out;
}

Polygon translated(const Polygon& poly, Vec2 d) {
  return mapVertices(poly, [d](Vec2 v) { return v + d; });
}

Polygon centredOnCentroid(const Polygon& poly) { return translated(poly, -areaCentroid(poly)); }

Polygon transformed(const Polygon& poly, const Pose2& pose) {
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  const Vec2 t{pose.x, pose.y};
  return mapVertices(poly, [=](Vec2 v) { return t + rotate(v, c, s); });
}

Polygon negated(const Polygon& poly) {
  return mapVertices(poly, [](Vec2 v) { return -v; });
}

Box2 bounds(const Loop& loop) {
  Box2 b{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
         -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (Vec2 v : loop) {
    b.xmin = std::min(b.xmin, v.x); b.ymin = std::min(b.ymin, v.y);
    b.xmax = std::max(b.xmax, v.x); b.ymax = std::max(b.ymax, v.y);
  }
  return b;
}

Box2 bounds(const Polygon& poly) { return bounds(poly.outer); }

double maxRadius(const Polygon& poly) {
  double r = 0;
  for (Vec2 v : poly.outer) r = std::max(r, norm(v));
  return r;
}

bool pointInLoop(const Loop& loop, Vec2 p) {
  const size_t n = loop.size();
  int wn = 0;
  for (size_t i = 0; i < n; ++i) {
    Vec2 a = loop[i], b = loop[(i + 1) % n];
    if (pointSegmentDistance(p, a, b) <= 1e-12) return true;
    if (a.y <= p.y) {
      if (b.y > p.y && cross(b - a, p - a) > 0) ++wn;
    } else {
      if (b.y <= p.y && cross(b - a, p - a) < 0) --wn;
    }
  }
  return wn != 0;
}

bool pointInPolygon(const Polygon& poly, Vec2 p) {
  if (!pointInLoop(poly.outer, p)) return false;
  for (const Loop& h : poly.holes) {
    // On a hole's boundary is still part of the (closed) polygon.
    const size_t n = h.size();
    for (size_t i = 0; i < n; ++i)
      if (pointSegmentDistance(p, h[i], h[(i + 1) % n]) <= 1e-12) return true;
    if (pointInLoop(h, p)) return false;
  }
  return true;
}

static int orientSign(Vec2 a, Vec2 b, Vec2 c) {
  double v = cross(b - a, c - a);
  return (v > 0) - (v < 0);
}

static bool onSegment(Vec2 a, Vec2 b, Vec2 p) {
  return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
         p.y <= std::max(a.y, b.y);
}

bool segmentsIntersect(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  int o1 = orientSign(a, b, c), o2 = orientSign(a, b, d), o3 = orientSign(c, d, a), o4 = orientSign(c, d, b);
  if (o1 != o2 && o3 != o4) return true;
  if (o1 == 0 && onSegment(a, b, c)) return true;
  if (o2 == 0 && onSegment(a, b, d)) return true;
  if (o3 == 0 && onSegment(c, d, a)) return true;
  if (o4 == 0 && onSegment(c, d, b)) return true;
  return false;
}

namespace {
Vec2 closestOnSegment(Vec2 p, Vec2 a, Vec2 b) {
  Vec2 ab = b - a;
  double l2 = norm2(ab);
  double t = l2 > 0 ? std::clamp(dot(p - a, ab) / l2, 0.0, 1.0) : 0.0;
  return a + t * ab;
}
} // namespace

double pointSegmentDistance(Vec2 p, Vec2 a, Vec2 b) { return norm(p - closestOnSegment(p, a, b)); }

double pointSegmentDistanceSquared(Vec2 p, Vec2 a, Vec2 b) { return norm2(p - closestOnSegment(p, a, b)); }

namespace {

// Adjacent edges i → i+1 of a loop may only share their common vertex: reject one folding back
// along the other (collinear and pointing the same way from the shared vertex).
std::optional<std::string> foldBack(const Loop& loop) {
  const size_t n = loop.size();
  for (size_t i = 0; i < n; ++i) {
    const size_t j = (i + 1) % n;
    Vec2 p = loop[i], shared = loop[j], q = loop[(j + 1) % n];
    if (orientSign(p, shared, q) == 0 && dot(p - shared, q - shared) > 0)
      return "edges " + std::to_string(std::min(i, j)) + " and " + std::to_string(std::max(i, j)) + " overlap";
  }
  return std::nullopt;
}

// The edges of some loops as one segment list, remembering where each came from.
struct EdgeSet {
  std::vector<Segment2> segs;
  std::vector<std::pair<int, size_t>> from;  // (loop, edge index in it)
  std::vector<size_t> loop_size;
  void add(const Loop& l, int tag) {
    for (size_t i = 0; i < l.size(); ++i) {
      segs.push_back({l[i], l[(i + 1) % l.size()]});
      from.emplace_back(tag, i);
    }
    loop_size.push_back(l.size());
  }
  // Edges that follow each other in one loop always share a vertex and do not count.
  bool adjacent(size_t i, size_t j) const {
    if (from[i].first != from[j].first) return false;
    const size_t n = loop_size[size_t(from[i].first)];
    const size_t a = from[i].second, b = from[j].second;
    return (a + 1) % n == b || (b + 1) % n == a;
  }
  std::optional<std::pair<size_t, size_t>> meeting() const {
    return findMeetingPair(segs, [this](size_t i, size_t j) {
      return !adjacent(i, j) && segmentsIntersect(segs[i].a, segs[i].b, segs[j].a, segs[j].b);
    });
  }
};

} // namespace

std::optional<std::string> loopProblem(const Loop& loop) {
  const size_t n = loop.size();
  if (n < 3) return "a loop needs at least 3 vertices, got " + std::to_string(n);
  if (n > kMaxPolygonVertices)
    return "a loop has " + std::to_string(n) + " vertices, more than the " + std::to_string(kMaxPolygonVertices) +
           " accepted";
  for (size_t i = 0; i < n; ++i)
    if (!std::isfinite(loop[i].x) || !std::isfinite(loop[i].y))
      return "vertex " + std::to_string(i) + " is not a finite number";
  for (size_t i = 0; i < n; ++i)
    if (norm(loop[(i + 1) % n] - loop[i]) <= 1e-12)
      return "vertices " + std::to_string(i) + " and " + std::to_string((i + 1) % n) + " coincide";
  if (auto f = foldBack(loop)) return f;
  EdgeSet edges;
  edges.add(loop, 0);
  if (auto m = edges.meeting())
    return "the loop intersects itself (edges " + std::to_string(edges.from[m->first].second) + " and " +
           std::to_string(edges.from[m->second].second) + " meet)";
  if (std::abs(signedArea(loop)) <= 1e-14) return "the loop has zero area";
  return std::nullopt;
}

static bool loopsCross(const Loop& p, const Loop& q) {
  for (size_t i = 0; i < p.size(); ++i)
    for (size_t j = 0; j < q.size(); ++j)
      if (segmentsIntersect(p[i], p[(i + 1) % p.size()], q[j], q[(j + 1) % q.size()])) return true;
  return false;
}

std::optional<PolygonIssue> polygonIssue(const Polygon& poly) {
  if (poly.holes.size() > kMaxPolygonHoles)
    return PolygonIssue{-1, "the polygon has " + std::to_string(poly.holes.size()) + " holes, more than the " +
                                std::to_string(kMaxPolygonHoles) + " accepted"};
  size_t total = poly.outer.size();
  for (const Loop& h : poly.holes) total += h.size();
  if (total > kMaxPolygonVertices)
    return PolygonIssue{-1, "the polygon has " + std::to_string(total) + " vertices, more than the " +
                                std::to_string(kMaxPolygonVertices) + " accepted"};
  if (auto r = loopProblem(poly.outer)) return PolygonIssue{-1, "outer loop: " + *r};
  for (size_t h = 0; h < poly.holes.size(); ++h)
    if (auto r = loopProblem(poly.holes[h])) return PolygonIssue{int(h), *r};
  if (poly.holes.empty()) return std::nullopt;
  // Each loop is simple; now any two loops meeting (one sweep over all their edges).
  EdgeSet edges;
  edges.add(poly.outer, 0);
  for (size_t h = 0; h < poly.holes.size(); ++h) edges.add(poly.holes[h], int(h) + 1);
  if (auto m = edges.meeting()) {
    const int a = std::min(edges.from[m->first].first, edges.from[m->second].first);
    const int b = std::max(edges.from[m->first].first, edges.from[m->second].first);
    if (a == 0) return PolygonIssue{b - 1, "crosses or touches the outer loop"};
    return PolygonIssue{b - 1, "overlaps hole " + std::to_string(a - 1)};
  }
  // No loops meet, so a loop lies inside another exactly when one of its vertices does.
  std::vector<Box2> box(poly.holes.size());
  for (size_t h = 0; h < poly.holes.size(); ++h) {
    box[h] = bounds(poly.holes[h]);
    if (!pointInLoop(poly.outer, poly.holes[h][0])) return PolygonIssue{int(h), "lies outside the outer loop"};
  }
  for (size_t h = 0; h < poly.holes.size(); ++h)
    for (size_t g = 0; g < h; ++g) {
      const bool hInG = box[g].contains(poly.holes[h][0]) && pointInLoop(poly.holes[g], poly.holes[h][0]);
      const bool gInH = box[h].contains(poly.holes[g][0]) && pointInLoop(poly.holes[h], poly.holes[g][0]);
      if (hInG || gInH) return PolygonIssue{int(h), "overlaps hole " + std::to_string(g)};
    }
  return std::nullopt;
}

std::optional<std::string> polygonProblem(const Polygon& poly) {
  auto i = polygonIssue(poly);
  if (!i) return std::nullopt;
  return i->hole < 0 ? i->reason : "hole " + std::to_string(i->hole) + ": " + i->reason;
}

static bool anyEdgesCross(const Polygon& a, const Polygon& b) {
  auto loopsOf = [](const Polygon& p) {
    std::vector<const Loop*> v{&p.outer};
    for (const Loop& h : p.holes) v.push_back(&h);
    return v;
  };
  for (const Loop* la : loopsOf(a))
    for (const Loop* lb : loopsOf(b))
      if (loopsCross(*la, *lb)) return true;
  return false;
}

bool polygonsOverlap(const Polygon& a, const Polygon& b) {
  Box2 ba = bounds(a), bb = bounds(b);
  if (ba.xmax < bb.xmin || bb.xmax < ba.xmin || ba.ymax < bb.ymin || bb.ymax < ba.ymin) return false;
  if (anyEdgesCross(a, b)) return true;
  return pointInPolygon(b, a.outer[0]) || pointInPolygon(a, b.outer[0]);
}

Loop convexHull(std::vector<Vec2> pts) {
  std::sort(pts.begin(), pts.end(), [](Vec2 a, Vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  if (pts.size() < 3) return pts;
  Loop h(2 * pts.size());
  size_t k = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(h[k - 1] - h[k - 2], pts[i] - h[k - 2]) <= 0) --k;
    h[k++] = pts[i];
  }
  for (size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 1] - h[k - 2], pts[i] - h[k - 2]) <= 0) --k;
    h[k++] = pts[i];
  }
  h.resize(k - 1);
  return h;
}

Loop wallRectangle(Vec2 from, Vec2 to, double thickness) {
  Vec2 d = normalized(to - from);
  Vec2 n = 0.5 * thickness * perpLeft(d);
  return {from - n, to - n, to + n, from + n};
}

} // namespace lcnp
