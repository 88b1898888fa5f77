#pragma once
// C-space as plain data: one θ slice (occupancy bytes and the exact C-obstacle boundary), the facet
// mesh ready for flat shading, and the context highlight (a cell and its 6 neighbours).
#include "core/cspace/cspace.h"
#include "core/view/palette.h"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace lcnp {

struct SliceDrawing {
  int k = 0;                      // slice index
  double theta = 0;               // its angle, radians
  int nx = 0, ny = 0;
  Box2 workspace;
  std::vector<uint8_t> occupied;  // nx·ny bytes, 1 = occupied, row j (y) after row j-1, i fastest
  std::vector<Segment> boundary;  // exact C-obstacle boundary at theta, table frame
};

/// Slice k of the grid (wrapped into [0, nt)) with the boundary of every obstacle at its angle.
/// `objectLocal` and `obstacles` must be the ones the grid was built from; pass empty obstacles
/// to skip the boundary.
SliceDrawing drawSlice(const OccupancyGrid& grid, int k, const Polygon& objectLocal,
                       const std::vector<Polygon>& obstacles);

/// RGBA bytes (4 per cell, same order as `occupied`) in the palette's free/occupied colours.
std::vector<uint8_t> sliceRgba(const SliceDrawing& s);

struct CellBox {
  Cell cell;
  Box2 rect;              // the cell's x–y square
  double theta = 0;       // its slice angle
  bool in_grid = true;    // false when x/y leave the grid (counts as occupied)
  bool occupied = false;
  Role role = Role::CurrentCell;
};

struct ContextHighlight {
  CellBox current;
  std::array<CellBox, 6> neighbours;  // DESIGN.md order: +x, −x, +y, −y, +θ, −θ
  uint8_t bits = 0;                    // the context, bit d set when neighbour d is occupied
  std::string bit_string;              // "+x −x +y −y +θ −θ" as '0'/'1', bit 0 first
};

/// The context of a cell, as the engine computes it (OccupancyGrid::context), with geometry to draw.
ContextHighlight contextHighlight(const OccupancyGrid& grid, Cell c);

/// Facet mesh flattened for drawing: three vertices per triangle with the triangle's unit normal,
/// in view coordinates u = (x − xmin)/(xmax − xmin), v = (y − ymin)/(ymax − ymin), w = θ/2π, so the
/// C-space is the unit cube. Degenerate triangles are dropped.
struct FacetDrawing {
  std::vector<std::array<float, 3>> positions;
  std::vector<std::array<float, 3>> normals;  // one per vertex (equal within a triangle)
  size_t triangleCount() const { return positions.size() / 3; }
};
FacetDrawing drawFacets(const FacetMesh& mesh, const Box2& workspace);

/// A pose in the facet view's unit cube (θ wrapped).
std::array<float, 3> cubePoint(const Pose2& p, const Box2& workspace);

} // namespace lcnp
