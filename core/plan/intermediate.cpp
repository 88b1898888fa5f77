#include "core/plan/intermediate.h"

#include <algorithm>
#include <cmath>
#include <set>

namespace lcnp {

namespace {

double gapOf(const Pose2& a, const Pose2& b, double d_max) {
  return std::hypot(a.x - b.x, a.y - b.y, d_max * wrapPi(a.theta - b.theta));
}

struct Spacings {
  double lo, hi;
};
Spacings spacings(const GridSpec& spec, const IntermediateOptions& o) {
  const double lo = o.min_spacing > 0 ? o.min_spacing : 2 * std::min(spec.dx(), spec.dy());
  return {lo, o.max_spacing > 0 ? std::max(o.max_spacing, lo) : 4 * lo};
}

} // namespace

PlannedPath withIntermediatePoints(const GridSpec& spec, const PlannedPath& path, const IntermediateOptions& opt) {
  if (!path.found || path.cells.size() < 2 || path.segments.empty()) return path;
  const Spacings sp = spacings(spec, opt);
  // Breakpoints: indices into path.cells where a waypoint stands (0 = the start, last = the goal).
  std::set<size_t> breaks;
  size_t off = 0;
  const size_t last = path.cells.size() - 1;
  breaks.insert(0);
  for (size_t s = 0; s < path.segments.size(); ++s) {
    const size_t a = off, b = std::min(last, off + size_t(path.segments[s].steps));
    off = b;
    breaks.insert(b);
    const size_t steps = b - a;
    if (steps < 2) continue;
    const Pose2 pa = s == 0 ? path.waypoints.front() : spec.cellCentre(path.cells[a]);
    const Pose2 pb = s + 1 == path.segments.size() ? path.waypoints.back() : spec.cellCentre(path.cells[b]);
    // The longest gap counts θ (normalized); the shortest is the sensor's, in x–y (a turn in place
    // has no x–y length and is not split: the position sensor cannot tell its pieces apart).
    const double len = gapOf(pa, pb, opt.d_max), xy = std::hypot(pa.x - pb.x, pa.y - pb.y);
    const double per = xy / double(steps);
    // Equal pieces no longer than hi, none shorter than lo.
    int pieces = int(std::ceil(len / sp.hi - 1e-9));
    pieces = std::min(pieces, int(std::floor(xy / sp.lo + 1e-9)));
    pieces = std::min(std::max(pieces, 1), int(steps));
    for (int q = 1; q < pieces; ++q) breaks.insert(a + size_t(std::lround(double(q) * double(steps) / pieces)));
    // The approach point before a turn.
    if (opt.turns && s + 1 < path.segments.size() && per > 0) {
      const size_t back = size_t(std::ceil(sp.lo / per - 1e-9));
      if (back < steps) {
        const size_t at = b - back;
        const auto prev = std::prev(breaks.lower_bound(at));  // the breakpoint before it in this segment
        if (double(at - *prev) * per >= sp.lo - 1e-9) breaks.insert(at);
      }
    }
  }
  PlannedPath r = path;
  r.segments.clear();
  r.waypoints.clear();
  r.waypoints.push_back(path.waypoints.front());
  std::vector<size_t> bs(breaks.begin(), breaks.end());
  for (size_t n = 1; n < bs.size(); ++n) {
    const Cell from = path.cells[bs[n - 1]], to = path.cells[bs[n]];
    const int dir = neighbourDirection(spec, path.cells[bs[n - 1]], path.cells[bs[n - 1] + 1]);
    r.segments.push_back(PathSegment{dir, from, to, int(bs[n] - bs[n - 1])});
    if (n + 1 < bs.size()) r.waypoints.push_back(spec.cellCentre(to));
  }
  r.waypoints.push_back(path.waypoints.back());
  return r;
}

SpacingCount waypointSpacing(const GridSpec& spec, const PlannedPath& path, const IntermediateOptions& opt) {
  const Spacings sp = spacings(spec, opt);
  SpacingCount c;
  for (size_t i = 1; i < path.waypoints.size(); ++i) {
    const Pose2 &a = path.waypoints[i - 1], &b = path.waypoints[i];
    ++c.gaps;
    c.long_gaps += gapOf(a, b, opt.d_max) > sp.hi + 1e-9;
    c.short_gaps += std::hypot(a.x - b.x, a.y - b.y) < sp.lo - 1e-9;
  }
  return c;
}

} // namespace lcnp
