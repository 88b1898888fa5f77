#pragma once
// The exact peer pipeline: CGAL's Minkowski_sum_2 (Epeck, reduced convolution) per obstacle and
// slice, then the same rasterization as ours (SliceRaster). Used by the oracle test and bench_cspace.
#include "core/cspace/cspace.h"
#include "core/cspace/raster.h"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_with_holes_2.h>
#include <CGAL/minkowski_sum_2.h>

#include <cmath>
#include <vector>

namespace lcnp::cgal {

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using CPolygon = CGAL::Polygon_2<K>;
using CPwh = CGAL::Polygon_with_holes_2<K>;

inline CPolygon toCgal(const Loop& l) {
  CPolygon p;
  for (Vec2 v : l) p.push_back(K::Point_2(v.x, v.y));
  return p;
}

/// Outer counter-clockwise, holes clockwise (as CGAL wants them).
inline CPwh toCgal(const Polygon& in) {
  Polygon p = in;
  normalizeOrientation(p);
  CPwh out(toCgal(p.outer));
  for (const Loop& h : p.holes) out.add_hole(toCgal(h));
  return out;
}

/// −M turned by θ, the same doubles our convolution uses.
inline Polygon negatedRotated(const Polygon& objectLocal, double theta) {
  return transformed(negated(objectLocal), Pose2{0, 0, theta});
}

inline CPwh cobstacle(const Polygon& obstacle, const Polygon& objectLocal, double theta) {
  return CGAL::minkowski_sum_by_reduced_convolution_2(toCgal(obstacle), toCgal(negatedRotated(objectLocal, theta)));
}

inline void appendLoopMoves(const CPolygon& p, std::vector<Move>& out) {
  const size_t n = p.size();
  for (size_t i = 0; i < n; ++i) {
    const auto& a = p[i];
    const auto& b = p[(i + 1) % n];
    Vec2 va{CGAL::to_double(a.x()), CGAL::to_double(a.y())}, vb{CGAL::to_double(b.x()), CGAL::to_double(b.y())};
    out.push_back(Move{va, vb - va});
  }
}

/// Boundary of the sum as closed moves (outer CCW, holes CW), in doubles.
inline std::vector<Move> boundaryMoves(const CPwh& s) {
  std::vector<Move> out;
  if (!s.is_unbounded()) appendLoopMoves(s.outer_boundary(), out);
  for (auto h = s.holes_begin(); h != s.holes_end(); ++h) appendLoopMoves(*h, out);
  return out;
}

/// Exact point-in-region test (the boundary counts as inside).
inline bool contains(const CPwh& s, Vec2 p) {
  K::Point_2 q(p.x, p.y);
  if (!s.is_unbounded() && s.outer_boundary().bounded_side(q) == CGAL::ON_UNBOUNDED_SIDE) return false;
  for (auto h = s.holes_begin(); h != s.holes_end(); ++h)
    if (h->bounded_side(q) == CGAL::ON_BOUNDED_SIDE) return false;
  return true;
}

/// The same grid as buildOccupancy, with every C-obstacle from CGAL. If `crossed` is given it gets,
/// per cell, whether a CGAL boundary edge touches the cell (where the two may differ).
inline OccupancyGrid buildOccupancyCgal(const Polygon& objectLocal, const std::vector<Polygon>& obstacles, const GridSpec& spec,
                                        std::vector<uint8_t>* crossed = nullptr) {
  OccupancyGrid grid(spec);
  if (crossed) crossed->assign(spec.cellCount(), 0);
  SliceRaster raster(spec);
  std::vector<CPwh> cobs(obstacles.size());
  std::vector<Box2> boxes;
  for (size_t i = 0; i < obstacles.size(); ++i) {
    cobs[i] = toCgal(obstacles[i]);
    boxes.push_back(bounds(obstacles[i]));
  }
  for (int k = 0; k < spec.nt; ++k) {
    const double th = k * spec.dtheta();
    Polygon m = negatedRotated(objectLocal, th);
    Box2 nb = bounds(m);
    uint8_t* slice = grid.slice(k);
    const Box2& W = spec.workspace;
    CellRange fr = raster.cellsInside({W.xmin + nb.xmax, W.ymin + nb.ymax, W.xmax + nb.xmin, W.ymax + nb.ymin});
    raster.markOutside(slice, fr);
    if (fr.empty()) continue;
    CPwh cm = toCgal(m);
    for (size_t i = 0; i < obstacles.size(); ++i) {
      const Box2& b = boxes[i];
      CellRange r = raster.cellsTouching({b.xmin + nb.xmin, b.ymin + nb.ymin, b.xmax + nb.xmax, b.ymax + nb.ymax}).intersect(fr);
      if (r.empty()) continue;
      CPwh s = CGAL::minkowski_sum_by_reduced_convolution_2(cobs[i], cm);
      std::vector<Move> moves = boundaryMoves(s);
      raster.fillRegion(slice, r, moves);
      if (crossed) {
        std::vector<Segment> segs = segmentsOf(moves);
        raster.markTouched(crossed->data() + size_t(k) * spec.nx * spec.ny, r, segs);
      }
    }
  }
  return grid;
}

}  // namespace lcnp::cgal
