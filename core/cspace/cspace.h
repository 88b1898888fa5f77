#pragma once
// C-space obstacles of §4.2.4 in 2+1D: per θ slice the trace convolution of every obstacle with the
// negated, rotated object, its edges quantized conservatively and its interior filled (non-zero
// winding number), plus the workspace edge; and the facets (contact surfaces) as a mesh.
#include "core/cspace/grid.h"
#include "core/geom/trace.h"
#include "core/util/cancel.h"

#include <array>
#include <functional>
#include <vector>

namespace lcnp {

/// Exact C-obstacle boundary of one obstacle for the object at angle theta, table frame (the
/// convolution moves): the region of non-zero winding number is obstacle ⊕ (−object rotated by θ),
/// the set of reference-point positions where the object overlaps the obstacle.
std::vector<Segment> cobstacleBoundary(const Polygon& objectLocal, const Polygon& obstacle, double theta);

struct FacetMesh {
  std::vector<std::array<double, 3>> vertices;  // x, y, θ (radians)
  std::vector<std::array<int, 3>> triangles;
  size_t facet_count = 0;  // the facets (edge–vertex pairs) it was made from
};

/// One valid edge–vertex pair over the θ interval where it is valid: object_edge = true pairs edge
/// `edge` of the object with vertex `vertex` of obstacle `obstacle`, false pairs an obstacle edge with
/// an object vertex. Indices are into traceOf(...) of the polygon (moves / turns). theta0 ≤ theta1,
/// theta0 in [0, 2π); theta1 may exceed 2π when the interval wraps.
struct Facet {
  int obstacle = 0;
  bool object_edge = true;
  int edge = 0;
  int vertex = 0;
  double theta0 = 0, theta1 = 0;
};

struct CSpaceBuild {
  OccupancyGrid grid;
  std::vector<Facet> facets;
  FacetMesh mesh;
  std::vector<int> missed_facets;  // indices of facets whose whole θ interval falls between two slices
  double build_ms = 0;             // time of the occupancy build
};

/// The occupancy grid: a cell is occupied when the object at some pose within the cell's x–y square,
/// at the slice angle, overlaps an obstacle (touching counts) or leaves the workspace rectangle.
/// progress(done_slices, total) is told before each slice and at the end; `cancel` is polled before
/// each slice (then throws lcnp::Cancelled).
OccupancyGrid buildOccupancy(const Polygon& objectLocal, const std::vector<Polygon>& obstacles, const GridSpec& spec,
                             const std::function<void(int, int)>& progress = {}, const CancelToken& cancel = {});

/// Facets of every obstacle: one per valid edge–vertex pair over its θ interval.
std::vector<Facet> computeFacets(const Polygon& objectLocal, const std::vector<Polygon>& obstacles);
/// The contact surface of a facet at angle theta (table frame), when theta is within its interval.
Segment facetSegment(const Polygon& objectLocal, const std::vector<Polygon>& obstacles, const Facet& f, double theta);
/// Triangulates the facets (each a ruled surface in x, y, θ), sampled at most max_step apart in θ.
FacetMesh facetMesh(const Polygon& objectLocal, const std::vector<Polygon>& obstacles, const std::vector<Facet>& facets,
                    double max_step = 0.05);
/// Facets whose whole θ interval contains no slice angle k·2π/nt.
std::vector<int> missedFacets(const std::vector<Facet>& facets, int nt);

CSpaceBuild buildCSpace(const Polygon& objectLocal, const std::vector<Polygon>& obstacles, const GridSpec& spec,
                        bool with_facets = true, const std::function<void(int, int)>& progress = {},
                        const CancelToken& cancel = {});

} // namespace lcnp
