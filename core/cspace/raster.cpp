#include "core/cspace/raster.h"

#include <algorithm>
#include <cmath>

namespace lcnp {

namespace {
constexpr double kTouchEps = 1e-9;  // in cells: an edge this close to a cell's side touches it
// The scanlines run this far (in cells) above the row centres. The same vertex reaches us as slightly
// different doubles from its two moves (sums in a different order), so a vertex exactly on a scanline
// could be counted by both moves or by neither; vertices sit on row centres often (round numbers),
// at this odd offset practically never. Any point of a cell no edge touches decides the whole cell.
constexpr double kRowOffset = 0.7853981633974483e-7;
}

CellRange CellRange::intersect(const CellRange& o) const {
  return {std::max(i0, o.i0), std::min(i1, o.i1), std::max(j0, o.j0), std::min(j1, o.j1)};
}

SliceRaster::SliceRaster(const GridSpec& spec)
    : spec_(spec), ix_(1.0 / spec.dx()), iy_(1.0 / spec.dy()) {
  xs_.reserve(4096);
  sorted_.reserve(4096);
}

CellRange SliceRaster::cellsInside(const Box2& b) const {
  const Box2& W = spec_.workspace;
  CellRange r;
  r.i0 = std::max(0, int(std::ceil((b.xmin - W.xmin) * ix_ - kTouchEps)));
  r.i1 = std::min(spec_.nx - 1, int(std::floor((b.xmax - W.xmin) * ix_ + kTouchEps)) - 1);
  r.j0 = std::max(0, int(std::ceil((b.ymin - W.ymin) * iy_ - kTouchEps)));
  r.j1 = std::min(spec_.ny - 1, int(std::floor((b.ymax - W.ymin) * iy_ + kTouchEps)) - 1);
  return r;
}

CellRange SliceRaster::cellsTouching(const Box2& b) const {
  const Box2& W = spec_.workspace;
  double fx0 = (b.xmin - W.xmin) * ix_ - kTouchEps, fx1 = (b.xmax - W.xmin) * ix_ + kTouchEps;
  double fy0 = (b.ymin - W.ymin) * iy_ - kTouchEps, fy1 = (b.ymax - W.ymin) * iy_ + kTouchEps;
  if (fx1 < 0 || fy1 < 0 || fx0 > spec_.nx || fy0 > spec_.ny) return {};
  CellRange r;
  r.i0 = std::max(0, int(std::floor(fx0)));
  r.i1 = std::min(spec_.nx - 1, int(std::floor(fx1)));
  r.j0 = std::max(0, int(std::floor(fy0)));
  r.j1 = std::min(spec_.ny - 1, int(std::floor(fy1)));
  return r;
}

void SliceRaster::markOutside(uint8_t* slice, const CellRange& r) const {
  const int nx = spec_.nx, ny = spec_.ny;
  if (r.empty()) {
    std::fill(slice, slice + size_t(nx) * ny, uint8_t(1));
    return;
  }
  for (int j = 0; j < ny; ++j) {
    uint8_t* row = slice + size_t(j) * nx;
    if (j < r.j0 || j > r.j1) {
      std::fill(row, row + nx, uint8_t(1));
    } else {
      std::fill(row, row + r.i0, uint8_t(1));
      std::fill(row + r.i1 + 1, row + nx, uint8_t(1));
    }
  }
}

// Every cell of r the closed segment ab (cell coordinates) meets: per row band, the x extent of the
// part of the segment inside the band, widened by kTouchEps.
void SliceRaster::touchSegment(uint8_t* slice, const CellRange& r, Vec2 a, Vec2 b) const {
  const int nx = spec_.nx;
  const double ylo = std::min(a.y, b.y), yhi = std::max(a.y, b.y);
  const double xlo = std::min(a.x, b.x), xhi = std::max(a.x, b.x);
  const int jb = std::max(r.j0, int(std::floor(ylo - kTouchEps)));
  const int je = std::min(r.j1, int(std::floor(yhi + kTouchEps)));
  if (jb > je || xhi + kTouchEps < r.i0 || xlo - kTouchEps >= r.i1 + 1) return;
  const double dy = b.y - a.y;
  const double slope = dy != 0 ? (b.x - a.x) / dy : 0;
  for (int j = jb; j <= je; ++j) {
    double xa = xlo, xb = xhi;
    if (dy != 0) {  // the x extent within the band [j − ε, j + 1 + ε], clamped to the segment
      double x0 = a.x + (j - kTouchEps - a.y) * slope, x1 = x0 + (1 + 2 * kTouchEps) * slope;
      xa = std::max(xlo, std::min(x0, x1));
      xb = std::min(xhi, std::max(x0, x1));
    }
    const int ib = std::max(r.i0, int(std::floor(xa - kTouchEps)));
    const int ie = std::min(r.i1, int(std::floor(xb + kTouchEps)));
    uint8_t* row = slice + size_t(j) * nx;
    for (int i = ib; i <= ie; ++i) row[i] = 1;
  }
}

void SliceRaster::fillRegion(uint8_t* slice, const CellRange& r, const std::vector<Move>& moves) {
  if (r.empty()) return;
  const Box2& W = spec_.workspace;
  const int h = r.j1 - r.j0 + 1;
  // Crossings of the edges with the scanlines y = j + ½ + kRowOffset (half-open in y). A downward edge adds +1
  // to the winding number of the centres right of it (counter-clockwise = positive); `col` is the
  // first cell whose centre lies right of the crossing.
  xs_.clear();
  for (const Move& m : moves) {
    Vec2 a{(m.p.x - W.xmin) * ix_, (m.p.y - W.ymin) * iy_};
    Vec2 b{(m.p.x + m.d.x - W.xmin) * ix_, (m.p.y + m.d.y - W.ymin) * iy_};
    touchSegment(slice, r, a, b);
    if (a.y == b.y) continue;
    const bool down = b.y < a.y;
    const double ylo = down ? b.y : a.y, yhi = down ? a.y : b.y;
    const int jb = std::max(r.j0, int(std::ceil(ylo - 0.5 - kRowOffset)));
    const int je = std::min(r.j1, int(std::ceil(yhi - 0.5 - kRowOffset)) - 1);
    const double slope = (b.x - a.x) / (b.y - a.y);
    for (int j = jb; j <= je; ++j) {
      double x = a.x + (j + 0.5 + kRowOffset - a.y) * slope - 0.5;
      int col = x < r.i0 ? r.i0 : x >= r.i1 + 1 ? r.i1 + 1 : int(std::floor(x)) + 1;
      xs_.push_back({j - r.j0, std::min(col, r.i1 + 1), down ? 1 : -1});
    }
  }
  // Bucket the crossings by row (counting sort), order each row's few by column, sweep the spans.
  rowStart_.assign(size_t(h) + 1, 0);
  for (const Crossing& c : xs_) ++rowStart_[size_t(c.row) + 1];
  for (int j = 0; j < h; ++j) rowStart_[size_t(j) + 1] += rowStart_[size_t(j)];
  sorted_.resize(xs_.size());
  fillPos_.assign(rowStart_.begin(), rowStart_.end() - 1);
  for (const Crossing& c : xs_) sorted_[size_t(fillPos_[size_t(c.row)]++)] = c;
  for (int j = 0; j < h; ++j) {
    Crossing* beg = sorted_.data() + rowStart_[size_t(j)];
    Crossing* end = sorted_.data() + rowStart_[size_t(j) + 1];
    if (beg == end) continue;
    for (Crossing* p = beg + 1; p < end; ++p)  // insertion sort: a handful per row
      for (Crossing* q = p; q > beg && q[-1].col > q->col; --q) std::swap(q[-1], q[0]);
    uint8_t* row = slice + size_t(r.j0 + j) * spec_.nx;
    int wn = 0, from = r.i0;
    for (Crossing* p = beg; p < end; ++p) {
      if (wn != 0 && p->col > from) std::fill(row + from, row + p->col, uint8_t(1));
      wn += p->sign;
      from = p->col;
    }
    if (wn != 0 && from <= r.i1) std::fill(row + from, row + r.i1 + 1, uint8_t(1));
  }
}

void SliceRaster::markTouched(uint8_t* slice, const CellRange& r, const std::vector<Segment>& segs) const {
  if (r.empty()) return;
  const Box2& W = spec_.workspace;
  for (const Segment& s : segs)
    touchSegment(slice, r, {(s.a.x - W.xmin) * ix_, (s.a.y - W.ymin) * iy_}, {(s.b.x - W.xmin) * ix_, (s.b.y - W.ymin) * iy_});
}

}  // namespace lcnp
