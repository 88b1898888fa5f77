#pragma once
// Rasterization of one θ slice: conservative quantization of the convolution edges (every cell an
// edge touches) and the interior fill by the non-zero winding rule: the edges' crossings with the
// row centres, bucketed by row, swept left to right (an active-edge scanline fill), within a cell
// rectangle.
#include "core/cspace/grid.h"
#include "core/geom/trace.h"

#include <vector>

namespace lcnp {

/// Inclusive cell rectangle [i0, i1] × [j0, j1].
struct CellRange {
  int i0 = 0, i1 = -1, j0 = 0, j1 = -1;
  bool empty() const { return i0 > i1 || j0 > j1; }
  CellRange intersect(const CellRange& o) const;
};

class SliceRaster {
 public:
  explicit SliceRaster(const GridSpec& spec);
  /// Cells whose closed square lies inside the box.
  CellRange cellsInside(const Box2& box) const;
  /// Cells whose closed square meets the box (conservative).
  CellRange cellsTouching(const Box2& box) const;
  /// Marks every cell of the slice outside r as occupied.
  void markOutside(uint8_t* slice, const CellRange& r) const;
  /// Marks, within r, every cell an edge of the closed moves touches and every cell whose centre has
  /// a non-zero winding number.
  void fillRegion(uint8_t* slice, const CellRange& r, const std::vector<Move>& moves);
  /// Marks, within r, only the cells the segments touch (used to find boundary-crossed cells).
  void markTouched(uint8_t* slice, const CellRange& r, const std::vector<Segment>& segs) const;

 private:
  void touchSegment(uint8_t* slice, const CellRange& r, Vec2 a, Vec2 b) const;
  GridSpec spec_;
  double ix_, iy_;  // 1/Δx, 1/Δy
  struct Crossing {
    int row, col, sign;
  };
  std::vector<Crossing> xs_, sorted_;
  std::vector<int> rowStart_, fillPos_;
};

}  // namespace lcnp
