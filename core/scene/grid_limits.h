#pragma once
// The cap on C-space grid sizes, shared by the scene reader, the session's parameters, the CLI and
// the C-space builder (core/cspace), so a grid too large for the machine is refused with the reason
// before anything is allocated.
#include <cstdint>
#include <optional>
#include <string>

namespace lcnp {

/// Most cells a C-space grid may have: 64 Mi. The occupancy grid takes a byte a cell; planning and
/// the context tables take several more, so a larger grid is refused.
constexpr int64_t kMaxGridCells = int64_t(64) << 20;

/// Why nx × ny × nt cells cannot be a grid (not positive, above kMaxGridCells), or nothing.
inline std::optional<std::string> gridSizeProblem(int64_t nx, int64_t ny, int64_t nt) {
  if (nx <= 0 || ny <= 0 || nt <= 0) return "grid sizes must be positive";
  const double cells = double(nx) * double(ny) * double(nt);
  if (cells > double(kMaxGridCells))
    return "a " + std::to_string(nx) + " x " + std::to_string(ny) + " x " + std::to_string(nt) + " grid has " +
           std::to_string(int64_t(cells)) + " cells, more than the " + std::to_string(kMaxGridCells) + " accepted";
  return std::nullopt;
}

} // namespace lcnp
