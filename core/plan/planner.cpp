#include "core/plan/planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>

namespace lcnp {

const char* searchKindName(SearchKind k) { return k == SearchKind::BestFirst ? "best" : "bfs"; }

bool parseSearchKind(const std::string& s, SearchKind& out) {
  if (s == "bfs" || s == "breadth-first") { out = SearchKind::BreadthFirst; return true; }
  if (s == "best" || s == "best-first" || s == "astar") { out = SearchKind::BestFirst; return true; }
  return false;
}

int neighbourDirection(const GridSpec& spec, Cell a, Cell b) {
  for (int d = 0; d < 6; ++d)
    if (spec.neighbour(a, d) == b) return d;
  return -1;
}

std::vector<PathSegment> mergeSegments(const GridSpec& spec, const std::vector<Cell>& cells) {
  std::vector<PathSegment> segs;
  for (size_t n = 1; n < cells.size(); ++n) {
    int d = neighbourDirection(spec, cells[n - 1], cells[n]);
    if (!segs.empty() && segs.back().dir == d) {
      segs.back().to = cells[n];
      ++segs.back().steps;
    } else {
      segs.push_back({d, cells[n - 1], cells[n], 1});
    }
  }
  return segs;
}

namespace {

// Flat-index neighbour arithmetic: no Cell objects in the inner loop.
struct Nbr {
  int nx, ny, nt;
  size_t slice;
  // Returns false when the neighbour leaves the x–y range.
  bool step(size_t idx, int i, int j, int k, int dir, size_t& out) const {
    switch (dir) {
      case 0: if (i + 1 >= nx) return false; out = idx + 1; return true;
      case 1: if (i == 0) return false; out = idx - 1; return true;
      case 2: if (j + 1 >= ny) return false; out = idx + size_t(nx); return true;
      case 3: if (j == 0) return false; out = idx - size_t(nx); return true;
      case 4: out = (k + 1 < nt) ? idx + slice : idx - size_t(nt - 1) * slice; return nt > 1;
      default: out = (k > 0) ? idx - slice : idx + size_t(nt - 1) * slice; return nt > 1;
    }
  }
  void decode(size_t idx, int& i, int& j, int& k) const {
    i = int(idx % size_t(nx));
    size_t r = idx / size_t(nx);
    j = int(r % size_t(ny));
    k = int(r / size_t(ny));
  }
};

struct SearchOut {
  bool found = false, cancelled = false;
  std::vector<size_t> path;  // flat indices start … goal
  size_t expanded = 0;
};

bool blockedCell(const OccupancyGrid& g, const std::vector<uint8_t>* marks, size_t idx) {
  return g.occ[idx] && (!marks || (*marks)[idx] != kMarkPassable);
}

// One 16-bit array over the grid padded with a blocked border in x and y: it holds "blocked",
// "unvisited" or the breadth-first distance, so the inner loop makes one load per neighbour, needs no
// bounds checks and no index decoding (neighbours are ±1, ±row, ±slice; θ wraps by range).
struct Padded {
  static constexpr uint16_t kFree = 0xFFFF, kBlocked = 0xFFFE;
  int px = 0, py = 0, nt = 0;
  size_t slice = 0, total = 0;
  std::vector<uint16_t>& d;
  // The buffer is kept per thread: repeated searches reuse it instead of faulting in fresh pages.
  static std::vector<uint16_t>& scratch() {
    thread_local std::vector<uint16_t> buf;
    return buf;
  }
  // Gray marks never reach here (planPath sends gray-marked grids to the cost search).
  Padded(const OccupancyGrid& g, const std::vector<uint8_t>* marks) : d(scratch()) {
    const GridSpec& sp = g.spec;
    px = sp.nx + 2, py = sp.ny + 2, nt = sp.nt;
    slice = size_t(px) * py;
    total = slice * nt;
    d.assign(total, kBlocked);
    for (int k = 0; k < nt; ++k)
      for (int j = 0; j < sp.ny; ++j) {
        const uint8_t* row = g.occ.data() + (size_t(k) * sp.ny + j) * sp.nx;
        const uint8_t* mrow = marks ? marks->data() + (size_t(k) * sp.ny + j) * sp.nx : nullptr;
        uint16_t* out = d.data() + k * slice + size_t(j + 1) * px + 1;
        for (int i = 0; i < sp.nx; ++i)
          out[i] = (row[i] && !(mrow && mrow[i] == kMarkPassable)) ? kBlocked : kFree;
      }
  }
  size_t of(size_t idx, const GridSpec& sp) const {
    Cell c = sp.cellOfIndex(idx);
    return size_t(c.k) * slice + size_t(c.j + 1) * px + (c.i + 1);
  }
  size_t back(size_t p, const GridSpec& sp) const {
    int k = int(p / slice);
    size_t r = p - k * slice;
    int j = int(r / px) - 1, i = int(r % px) - 1;
    return sp.index({i, j, k});
  }
  size_t step(size_t p, int dir) const {
    switch (dir) {
      case 0: return p + 1;
      case 1: return p - 1;
      case 2: return p + px;
      case 3: return p - px;
      case 4: return p + slice >= total ? p + slice - total : p + slice;
      default: return p >= slice ? p - slice : p + total - slice;
    }
  }
  // Labelled with a distance (not free, not blocked).
  bool at(size_t p, int dist) const { return d[p] < kBlocked && int(d[p]) == dist; }
};

// Breadth-first from the goal: a distance field, then descent from the start that keeps the
// previous direction whenever an equally short step allows it (long segments, still fewest steps).
SearchOut bfs(const OccupancyGrid& g, const PlanOptions& opt, size_t s, size_t t) {
  const GridSpec& sp = g.spec;
  SearchOut out;
  Padded P(g, opt.marks);
  const int ndir = sp.nt > 1 ? 6 : 4;
  const size_t ps = P.of(s, sp), pt = P.of(t, sp);
  thread_local std::vector<uint32_t> queue;
  queue.clear();
  P.d[pt] = 0;
  P.d[ps] = Padded::kFree;  // the start and goal cells are free (nearest free cells)
  queue.push_back(uint32_t(pt));
  size_t head = 0;
  bool reached = (ps == pt);
  while (head < queue.size() && !reached) {
    size_t cur = queue[head++];
    ++out.expanded;
    if ((out.expanded & 4095) == 0 && opt.cancel.cancelled()) { out.cancelled = true; return out; }
    const uint16_t nd = uint16_t(P.d[cur] + 1);
    if (nd >= Padded::kBlocked) break;  // paths longer than 65533 steps are not searched
    for (int d = 0; d < ndir; ++d) {
      size_t n = P.step(cur, d);
      if (P.d[n] != Padded::kFree) continue;
      P.d[n] = nd;
      if (n == ps) { reached = true; break; }
      queue.push_back(uint32_t(n));
    }
  }
  if (!reached) return out;
  out.found = true;
  size_t cur = ps;
  int prev = -1;
  out.path.push_back(s);
  while (cur != pt) {
    const int dc = P.d[cur];
    int best = -1;
    size_t bestN = 0;
    long bestScore = -1;
    for (int d = 0; d < ndir; ++d) {
      size_t n = P.step(cur, d);
      if (!P.at(n, dc - 1)) continue;
      // Keep going straight; at a turn take the direction with the longest straight run ahead.
      long run = 1;
      if (d != prev)
        for (size_t a = n; P.d[a] > 0; ++run) {
          size_t b = P.step(a, d);
          if (!P.at(b, int(P.d[a]) - 1)) break;
          a = b;
        }
      bool pref = opt.marks && (*opt.marks)[P.back(n, sp)] == kMarkPreferred;
      long score = (d == prev ? (1L << 40) : 0) + run * 2 + (pref ? 1 : 0);
      if (score > bestScore) { bestScore = score; best = d; bestN = n; }
    }
    if (best < 0) { out.found = false; return out; }  // cannot happen with a consistent field
    prev = best;
    cur = bestN;
    out.path.push_back(P.back(cur, sp));
  }
  return out;
}

constexpr double kTurnPenalty = 1e-3;

// Best-first (A*) from the start with unit steps (preferred cells cheaper, gray cells dearer by
// `gray`) and the admissible Manhattan heuristic in cells (θ distance taken the short way round).
// unit_marks: preferred and passable cells count as ordinary steps (breadth-first's lengths).
SearchOut best(const OccupancyGrid& g, const PlanOptions& opt, double gray, bool unit_marks, size_t s, size_t t) {
  const GridSpec& sp = g.spec;
  Nbr nb{sp.nx, sp.ny, sp.nt, size_t(sp.nx) * sp.ny};
  SearchOut out;
  const double prefCost = unit_marks ? 1.0 : std::min(1.0, std::max(1e-3, opt.preferred_cost));
  const double passCost = unit_marks ? 1.0 : std::max(1e-3, opt.passable_cost);
  const double minStep = opt.marks ? std::min({1.0, prefCost, passCost}) : 1.0;
  // The cost of stepping into cell n: preferred cells cheaper, passable occupied cells at their own
  // cost, gray cells dearer.
  auto stepCost = [&](size_t n) {
    if (!opt.marks) return 1.0;
    uint8_t m = (*opt.marks)[n];
    if (m == kMarkPreferred) return prefCost;
    if (m == kMarkPassable && g.occ[n]) return passCost;
    if (m == kMarkGray) return 1.0 + gray;
    return 1.0;
  };
  int ti, tj, tk;
  nb.decode(t, ti, tj, tk);
  auto h = [&](int i, int j, int k) { return minStep * double(std::abs(i - ti) + std::abs(j - tj) + thetaSteps(sp, k, tk)); };
  const double inf = std::numeric_limits<double>::infinity();
  // Per-thread buffers, reused by repeated searches. Costs in double: gray costs are large and the
  // turn penalty must still count on top of them.
  thread_local std::vector<double> gcost;
  thread_local std::vector<uint8_t> state;  // bit 7 closed, low 3 bits: direction we came by
  gcost.assign(sp.cellCount(), inf);
  state.assign(sp.cellCount(), 0);
  struct Item { double f; uint32_t idx; };
  auto cmp = [](const Item& a, const Item& b) { return a.f > b.f; };
  thread_local std::vector<Item> heap;
  heap.clear();
  gcost[s] = 0;
  state[s] = 7;  // no parent
  int si, sj, sk;
  nb.decode(s, si, sj, sk);
  heap.push_back({h(si, sj, sk), uint32_t(s)});
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), cmp);
    Item it = heap.back();
    heap.pop_back();
    size_t cur = it.idx;
    if (state[cur] & 0x80) continue;
    state[cur] |= 0x80;
    ++out.expanded;
    if ((out.expanded & 4095) == 0 && opt.cancel.cancelled()) { out.cancelled = true; return out; }
    if (cur == t) { out.found = true; break; }
    int i, j, k;
    nb.decode(cur, i, j, k);
    for (int d = 0; d < 6; ++d) {
      size_t n;
      if (!nb.step(cur, i, j, k, d, n) || (state[n] & 0x80) || blockedCell(g, opt.marks, n)) continue;
      double c = stepCost(n);
      // A turn costs a little (far less than a step), so among equally short paths the search
      // keeps to straight runs.
      if ((state[cur] & 7) != 7 && (state[cur] & 7) != d) c += kTurnPenalty;
      double ng = gcost[cur] + c;
      if (ng >= gcost[n]) continue;
      gcost[n] = ng;
      state[n] = uint8_t(d);
      int ni, nj, nk;
      nb.decode(n, ni, nj, nk);
      heap.push_back({ng + h(ni, nj, nk), uint32_t(n)});
      std::push_heap(heap.begin(), heap.end(), cmp);
    }
  }
  if (!out.found) return out;
  // Walk back from the goal over closed cells whose cost is exactly one step less (every closed cell
  // has its optimal cost), keeping the direction when an equally cheap step allows it, else taking
  // the direction with the longest such run: long segments, same optimal cost.
  auto onPath = [&](size_t from, size_t to) {  // "to" precedes "from" on an optimal path
    return (state[to] & 0x80) && std::abs(double(gcost[to]) + stepCost(from) - double(gcost[from])) < 2e-3;
  };
  size_t cur = t;
  int prev = -1;
  out.path.push_back(cur);
  while (cur != s) {
    int i, j, k;
    nb.decode(cur, i, j, k);
    int bestDir = -1;
    size_t bestN = 0;
    long bestScore = -1;
    for (int d = 0; d < 6; ++d) {
      size_t n;
      if (!nb.step(cur, i, j, k, d, n) || !onPath(cur, n)) continue;
      long run = 1;
      if (d != prev)
        for (size_t a = n, b; run < (1 << 20) && a != s; ++run, a = b) {
          int ai, aj, ak;
          nb.decode(a, ai, aj, ak);
          if (!nb.step(a, ai, aj, ak, d, b) || !onPath(a, b)) break;
        }
      long score = (d == prev ? (1L << 40) : 0) + run;
      if (score > bestScore) { bestScore = score; bestDir = d; bestN = n; }
    }
    if (bestDir < 0) {  // float drift: fall back to the stored parent direction
      int d = state[cur] & 7;
      nb.step(cur, i, j, k, d ^ 1, bestN);
    }
    prev = bestDir;
    cur = bestN;
    out.path.push_back(cur);
  }
  std::reverse(out.path.begin(), out.path.end());
  return out;
}

std::string cellText(Cell c) {
  return "(" + std::to_string(c.i) + ", " + std::to_string(c.j) + ", " + std::to_string(c.k) + ")";
}

} // namespace

PlannedPath planPath(const OccupancyGrid& grid, const Pose2& start, const Pose2& goal, const PlanOptions& opt) {
  auto t0 = std::chrono::steady_clock::now();
  PlannedPath r;
  const GridSpec& sp = grid.spec;
  auto finish = [&]() -> PlannedPath& {
    r.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return r;
  };
  if (grid.occ.size() != sp.cellCount() || sp.cellCount() == 0) {
    r.reason = "the occupancy grid is empty or does not match its spec";
    return finish();
  }
  if (opt.marks && opt.marks->size() != sp.cellCount()) {
    r.reason = "the cost marks do not match the grid size";
    return finish();
  }
  auto sc = sp.cellOf(start), gc = sp.cellOf(goal);
  if (!sc) { r.reason = "the start pose lies outside the grid's workspace"; return finish(); }
  if (!gc) { r.reason = "the goal pose lies outside the grid's workspace"; return finish(); }
  auto sf = grid.nearestFree(*sc), gf = grid.nearestFree(*gc);
  if (!sf || !gf) { r.reason = "every cell of the grid is occupied"; return finish(); }
  r.start_cell = *sf;
  r.goal_cell = *gf;
  r.start_snapped = *sf != *sc;
  r.goal_snapped = *gf != *gc;
  size_t s = sp.index(*sf), t = sp.index(*gf);

  const bool anyGray =
      opt.marks && std::find(opt.marks->begin(), opt.marks->end(), uint8_t(kMarkGray)) != opt.marks->end();
  SearchOut so;
  if (anyGray) {
    // Gray cells as a cost (§4.2.7 way 1): a cost search whatever the kind, so that when no path
    // avoids every gray cell the one through the fewest is taken, not one that ignores them all.
    // The automatic cost exceeds any simple path's total cost (cellCount steps at the dearest step
    // plus its turn penalty): avoiding gray always wins, fewest gray cells next, length last.
    const bool unit = opt.kind == SearchKind::BreadthFirst;
    const double dearest = unit ? 1.0 : std::max({1.0, opt.passable_cost, opt.preferred_cost});
    const double gray =
        opt.gray_cost > 0 ? opt.gray_cost : double(sp.cellCount()) * (dearest + kTurnPenalty) + 1.0;
    so = best(grid, opt, gray, unit, s, t);
  } else {
    so = opt.kind == SearchKind::BestFirst ? best(grid, opt, 0.0, false, s, t) : bfs(grid, opt, s, t);
  }
  r.expanded = so.expanded;
  if (so.cancelled) { r.reason = "cancelled"; return finish(); }
  if (!so.found) {
    r.reason = "no free path from cell " + cellText(*sf) + " to cell " + cellText(*gf) + " at resolution " +
               std::to_string(sp.nx) + "x" + std::to_string(sp.ny) + "x" + std::to_string(sp.nt);
    return finish();
  }
  r.found = true;
  r.cells.reserve(so.path.size());
  for (size_t idx : so.path) {
    r.cells.push_back(sp.cellOfIndex(idx));
    if (grid.occ[idx]) ++r.passable_cells;
    if (anyGray && (*opt.marks)[idx] == kMarkGray) ++r.gray_cells;
  }
  r.used_gray = r.gray_cells > 0;
  r.segments = mergeSegments(sp, r.cells);
  r.waypoints.push_back(start);
  for (size_t n = 0; n + 1 < r.segments.size(); ++n) r.waypoints.push_back(sp.cellCentre(r.segments[n].to));
  r.waypoints.push_back(goal);
  return finish();
}

int thetaSteps(const GridSpec& spec, int k, int k2) {
  const int dk = std::abs(k - k2);
  return std::min(dk, spec.nt - dk);
}

PathPlace placeOnPath(const PlannedPath& path, const GridSpec& spec, Cell c) {
  PathPlace out;
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < path.cells.size(); ++i) {
    const Cell& q = path.cells[i];
    const double dk = thetaSteps(spec, q.k, c.k);
    const double d = double(q.i - c.i) * (q.i - c.i) + double(q.j - c.j) * (q.j - c.j) + dk * dk;
    if (d < best) best = d, out.path_cell = i;
  }
  out.distance_cells = std::sqrt(best);
  out.at_goal = out.path_cell + 1 == path.cells.size();
  if (path.segments.empty()) return out;
  // Segment s covers path cells [sum of earlier steps, + its steps]; a shared end cell starts the next.
  size_t seg = 0, first = 0;
  while (seg + 1 < path.segments.size() && out.path_cell >= first + size_t(path.segments[seg].steps))
    first += path.segments[seg++].steps;
  out.segment = int(seg);
  return out;
}

} // namespace lcnp
