#pragma once
// Polygons with loops (§4.2.1): one outer loop (CCW) and holes (CW), vertices without repeats.
#include "core/geom/vec2.h"

#include <optional>
#include <string>
#include <vector>

namespace lcnp {

using Loop = std::vector<Vec2>;

struct Polygon {
  Loop outer;               // counter-clockwise once normalized
  std::vector<Loop> holes;  // clockwise once normalized
};

struct Box2 {
  double xmin = 0, ymin = 0, xmax = 0, ymax = 0;
  bool contains(Vec2 p) const { return p.x >= xmin && p.x <= xmax && p.y >= ymin && p.y <= ymax; }
};

/// Signed area of a loop (> 0 for CCW).
double signedArea(const Loop& loop);
/// Area of the polygon (outer minus holes), > 0.
double area(const Polygon& poly);
/// Area centroid of the polygon with its holes.
Vec2 areaCentroid(const Polygon& poly);
/// Outer CCW, holes CW.
void normalizeOrientation(Polygon& poly);
/// Translate every vertex by d.
Polygon translated(const Polygon& poly, Vec2 d);
/// Translates the polygon so its area centroid is at the origin (the object-frame convention).
Polygon centredOnCentroid(const Polygon& poly);
/// Places an object-frame polygon at a pose (table frame).
Polygon transformed(const Polygon& poly, const Pose2& pose);
/// The polygon with every vertex negated (−P, §4.2.4); orientation is kept (a point reflection).
Polygon negated(const Polygon& poly);
Box2 bounds(const Polygon& poly);
Box2 bounds(const Loop& loop);
/// Largest distance of a vertex from the origin (d_max of §4.2.1 for an object-frame polygon).
double maxRadius(const Polygon& poly);

/// Winding-number point test for one loop (boundary counts as inside).
bool pointInLoop(const Loop& loop, Vec2 p);
/// Inside the outer loop and outside every hole.
bool pointInPolygon(const Polygon& poly, Vec2 p);

/// Proper or touching intersection of closed segments ab and cd.
bool segmentsIntersect(Vec2 a, Vec2 b, Vec2 c, Vec2 d);
/// Distance from p to segment ab.
double pointSegmentDistance(Vec2 p, Vec2 a, Vec2 b);
/// Its square, without the square root (for tests against a radius in inner loops).
double pointSegmentDistanceSquared(Vec2 p, Vec2 a, Vec2 b);

/// Most vertices a polygon may have (all its loops together), and most holes. Validity is checked in
/// O(n log n) (a sweep, core/geom/segment_sweep.h), but what uses a polygon afterwards (convolution,
/// contact search) is not; a million-vertex polygon is refused at once.
constexpr size_t kMaxPolygonVertices = 100000;
constexpr size_t kMaxPolygonHoles = 1000;

/// A loop is simple when no two non-adjacent edges meet and no edge is degenerate.
/// Returns a reason when it is not (e.g. "edges 1 and 3 meet"). O(n log n).
std::optional<std::string> loopProblem(const Loop& loop);
/// What is wrong with a polygon, and where: hole -1 is the outer loop or the polygon as a whole.
struct PolygonIssue {
  int hole = -1;
  std::string reason;
};
/// Checks the caps, every loop, that holes lie inside the outer loop and no two loops meet.
std::optional<PolygonIssue> polygonIssue(const Polygon& poly);
/// polygonIssue as one message ("outer loop: …", "hole 2: overlaps hole 0").
std::optional<std::string> polygonProblem(const Polygon& poly);

/// Do the two polygons' interiors overlap (edge crossing or containment)? Touching counts.
bool polygonsOverlap(const Polygon& a, const Polygon& b);

/// Convex hull of points (Andrew's monotone chain), CCW, no collinear points.
Loop convexHull(std::vector<Vec2> pts);

/// Rectangle of a wall: the segment's length by `thickness`, centred on the segment (CCW).
Loop wallRectangle(Vec2 from, Vec2 to, double thickness);

} // namespace lcnp
