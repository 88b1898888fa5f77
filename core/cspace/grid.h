#pragma once
// The 2+1D occupancy grid of DESIGN.md's grid convention.
// Cell (i, j, k) has centre (xmin + (i+½)Δx, ymin + (j+½)Δy, k·2π/nt); θ wraps around.
#include "core/geom/polygon.h"
#include "core/scene/grid_limits.h"

#include <cstdint>
#include <optional>
#include <vector>

namespace lcnp {

struct Cell {
  int i = 0, j = 0, k = 0;
};
inline bool operator==(Cell a, Cell b) { return a.i == b.i && a.j == b.j && a.k == b.k; }
inline bool operator!=(Cell a, Cell b) { return !(a == b); }

/// Bits of a context, in DESIGN.md's order: +x, −x, +y, −y, +θ, −θ (bit 0 = +x).
enum ContextBit : uint8_t { kPlusX = 1, kMinusX = 2, kPlusY = 4, kMinusY = 8, kPlusTheta = 16, kMinusTheta = 32 };

struct GridSpec {
  int nx = 128, ny = 128, nt = 60;
  Box2 workspace{0, 0, 0.4572, 0.4572};

  double dx() const { return (workspace.xmax - workspace.xmin) / nx; }
  double dy() const { return (workspace.ymax - workspace.ymin) / ny; }
  double dtheta() const;  // 2π / nt
  size_t cellCount() const { return size_t(nx) * ny * nt; }
  bool inRange(Cell c) const { return c.i >= 0 && c.i < nx && c.j >= 0 && c.j < ny && c.k >= 0 && c.k < nt; }
  /// Linear index: i fastest, then j, then k (a slice is contiguous).
  size_t index(Cell c) const { return (size_t(c.k) * ny + c.j) * nx + c.i; }
  Cell cellOfIndex(size_t idx) const;
  /// Centre pose of a cell.
  Pose2 cellCentre(Cell c) const;
  /// The cell containing a pose (θ rounded to the nearest slice, wrapped); nullopt outside the workspace.
  std::optional<Cell> cellOf(const Pose2& p) const;
  /// Slice index nearest an angle (wrapped).
  int sliceOf(double theta) const;
  /// Neighbour in one of the 6 directions (dir 0..5 in context-bit order); θ wraps, x/y may leave the grid.
  Cell neighbour(Cell c, int dir) const;
};

/// Occupancy of every cell; 1 = occupied (the object there would overlap an obstacle or leave the table).
struct OccupancyGrid {
  GridSpec spec;
  std::vector<uint8_t> occ;  // spec.cellCount() entries

  OccupancyGrid() = default;
  explicit OccupancyGrid(const GridSpec& s) : spec(s), occ(s.cellCount(), 0) {}

  /// Out-of-range x/y counts as occupied (off the table); θ wraps.
  bool occupied(Cell c) const;
  void set(Cell c, bool v) { occ[spec.index(c)] = v ? 1 : 0; }
  size_t occupiedCount() const;
  /// 6-bit neighbour occupancy in DESIGN.md's bit order.
  uint8_t context(Cell c) const;
  /// Nearest free cell (breadth-first over the 6-neighbourhood, θ wrapping); nullopt if all occupied.
  std::optional<Cell> nearestFree(Cell c) const;
  /// Nearest free cell to a pose; a pose outside the workspace starts from the clamped cell.
  std::optional<Cell> nearestFree(const Pose2& p) const;
  /// Pointer to slice k (nx·ny bytes, row j = y index, i fastest).
  const uint8_t* slice(int k) const { return occ.data() + size_t(k) * spec.nx * spec.ny; }
  uint8_t* slice(int k) { return occ.data() + size_t(k) * spec.nx * spec.ny; }
};

} // namespace lcnp
