#include "core/cspace/grid.h"

#include <algorithm>
#include <cmath>
#include <deque>

namespace lcnp {


double GridSpec::dtheta() const { return kTwoPi / nt; }

Cell GridSpec::cellOfIndex(size_t idx) const {
  Cell c;
  c.i = int(idx % nx);
  idx /= nx;
  c.j = int(idx % ny);
  c.k = int(idx / ny);
  return c;
}

Pose2 GridSpec::cellCentre(Cell c) const {
  return {workspace.xmin + (c.i + 0.5) * dx(), workspace.ymin + (c.j + 0.5) * dy(), c.k * dtheta()};
}

int GridSpec::sliceOf(double theta) const {
  int k = int(std::lround(wrapTwoPi(theta) / dtheta()));
  return k % nt;
}

std::optional<Cell> GridSpec::cellOf(const Pose2& p) const {
  double fi = (p.x - workspace.xmin) / dx(), fj = (p.y - workspace.ymin) / dy();
  if (!(fi >= 0 && fj >= 0 && fi < nx && fj < ny)) return std::nullopt;
  return Cell{int(fi), int(fj), sliceOf(p.theta)};
}

Cell GridSpec::neighbour(Cell c, int dir) const {
  switch (dir) {
    case 0: ++c.i; break;
    case 1: --c.i; break;
    case 2: ++c.j; break;
    case 3: --c.j; break;
    case 4: c.k = (c.k + 1) % nt; break;
    default: c.k = (c.k + nt - 1) % nt; break;
  }
  return c;
}

bool OccupancyGrid::occupied(Cell c) const {
  if (c.i < 0 || c.i >= spec.nx || c.j < 0 || c.j >= spec.ny) return true;
  c.k = ((c.k % spec.nt) + spec.nt) % spec.nt;
  return occ[spec.index(c)] != 0;
}

size_t OccupancyGrid::occupiedCount() const {
  return size_t(std::count_if(occ.begin(), occ.end(), [](uint8_t v) { return v != 0; }));
}

uint8_t OccupancyGrid::context(Cell c) const {
  uint8_t bits = 0;
  for (int d = 0; d < 6; ++d)
    if (occupied(spec.neighbour(c, d))) bits |= uint8_t(1u << d);
  return bits;
}

std::optional<Cell> OccupancyGrid::nearestFree(Cell start) const {
  if (!spec.inRange(start)) return std::nullopt;
  if (!occupied(start)) return start;
  std::vector<uint8_t> seen(spec.cellCount(), 0);
  std::deque<Cell> q{start};
  seen[spec.index(start)] = 1;
  while (!q.empty()) {
    Cell c = q.front();
    q.pop_front();
    for (int d = 0; d < 6; ++d) {
      Cell n = spec.neighbour(c, d);
      if (!spec.inRange(n) || seen[spec.index(n)]) continue;
      if (!occupied(n)) return n;
      seen[spec.index(n)] = 1;
      q.push_back(n);
    }
  }
  return std::nullopt;
}

std::optional<Cell> OccupancyGrid::nearestFree(const Pose2& p) const {
  double fi = (p.x - spec.workspace.xmin) / spec.dx(), fj = (p.y - spec.workspace.ymin) / spec.dy();
  if (!std::isfinite(fi) || !std::isfinite(fj)) return std::nullopt;
  Cell c{std::clamp(int(std::floor(fi)), 0, spec.nx - 1), std::clamp(int(std::floor(fj)), 0, spec.ny - 1),
         spec.sliceOf(p.theta)};
  return nearestFree(c);
}

} // namespace lcnp
