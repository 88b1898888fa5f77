#include "core/exec/forward_chain.h"
#include "core/util/error.h"

#include <chrono>
#include <cmath>
#include <queue>
#include <unordered_map>
#include <unordered_set>

namespace lcnp {

ForwardChainResult forwardChainPlan(const OccupancyGrid& grid, ControllerLibrary& library, const SeededWorldFactory& world,
                                    const PlannedPath& nominal, const Pose2& start, const Pose2& goal,
                                    const EngineParams& params, const ForwardChainOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  ForwardChainResult r;
  const GridSpec& sp = grid.spec;
  if (!nominal.found || nominal.cells.empty()) throw InputError("", "", "forward chaining needs a nominal path to modify");
  const std::optional<Cell> sc = grid.nearestFree(start), gc = grid.nearestFree(goal);
  if (!sc || !gc) throw InputError("", "", "no free cell near the start or the goal");
  // The tube the local modification may use.
  std::unordered_set<size_t> tube;
  for (const Cell& c : nominal.cells)
    for (int dk = -opt.tube_slices; dk <= opt.tube_slices; ++dk)
      for (int dj = -opt.tube_cells; dj <= opt.tube_cells; ++dj)
        for (int di = -opt.tube_cells; di <= opt.tube_cells; ++di) {
          Cell n{c.i + di, c.j + dj, ((c.k + dk) % sp.nt + sp.nt) % sp.nt};
          if (sp.inRange(n) && !grid.occ[sp.index(n)]) tube.insert(sp.index(n));
        }
  tube.insert(sp.index(*sc));
  tube.insert(sp.index(*gc));
  auto h = [&](Cell c) {
    int dk = std::abs(c.k - gc->k);
    dk = std::min(dk, sp.nt - dk);
    return double(std::abs(c.i - gc->i) + std::abs(c.j - gc->j) + dk);
  };
  using Item = std::pair<double, size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> fringe;
  std::unordered_map<size_t, double> g;
  std::unordered_map<size_t, size_t> parent;
  std::unordered_set<size_t> closed;
  const size_t s = sp.index(*sc), goal_idx = sp.index(*gc);
  g[s] = 0;
  fringe.push({opt.heuristic_weight * h(*sc), s});
  bool found = false;
  while (!fringe.empty()) {
    if (opt.cancel.cancelled()) {
      r.path.reason = "cancelled";
      break;
    }
    const size_t x = fringe.top().second;
    fringe.pop();
    if (closed.count(x)) continue;
    closed.insert(x);
    if (x == goal_idx) {
      found = true;
      break;
    }
    if (++r.expanded > opt.max_expansions) {
      r.path.reason = "no path within " + std::to_string(opt.max_expansions) + " expansions";
      break;
    }
    const Cell xc = sp.cellOfIndex(x);
    for (int d = 0; d < 6; ++d) {  // ExpandAndCheck
      const Cell n = sp.neighbour(xc, d);
      if (!sp.inRange(n)) continue;
      const size_t ni = sp.index(n);
      if (grid.occ[ni] || !tube.count(ni) || closed.count(ni)) continue;
      const CellAccess a = cellAccess(grid, library, world, xc, n, params, opt.access);
      ++r.checks;
      double cost;
      if (a.accessible) {
        cost = std::max(1.0, a.mean_pushes);
      } else if (opt.prune_inaccessible) {
        ++r.pruned;
        continue;
      } else {
        cost = 4.0 * opt.access.max_pushes;
      }
      const double ng = g[x] + cost;
      auto it = g.find(ni);
      if (it != g.end() && it->second <= ng) continue;
      g[ni] = ng;
      parent[ni] = x;
      fringe.push({ng + opt.heuristic_weight * h(n), ni});
    }
  }
  r.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  PlannedPath& p = r.path;
  p.start_cell = *sc;
  p.goal_cell = *gc;
  if (!found) {
    if (p.reason.empty()) p.reason = "the goal cell is not accessible through the tube";
    return r;
  }
  std::vector<size_t> rev{goal_idx};
  while (rev.back() != s) rev.push_back(parent.at(rev.back()));
  for (auto it = rev.rbegin(); it != rev.rend(); ++it) p.cells.push_back(sp.cellOfIndex(*it));
  p.found = true;
  p.segments = mergeSegments(sp, p.cells);
  p.waypoints.push_back(start);
  for (size_t n = 0; n + 1 < p.segments.size(); ++n) p.waypoints.push_back(sp.cellCentre(p.segments[n].to));
  p.waypoints.push_back(goal);
  p.expanded = r.expanded;
  p.ms = r.ms;
  r.pushes = g[goal_idx];
  return r;
}

nlohmann::json toJson(const ForwardChainResult& r) {
  return {{"found", r.path.found}, {"reason", r.path.reason.empty() ? nlohmann::json() : nlohmann::json(r.path.reason)},
          {"cells", r.path.cells.empty() ? 0 : r.path.cells.size() - 1}, {"segments", r.path.segments.size()},
          {"expanded", r.expanded}, {"checks", r.checks}, {"pruned", r.pruned}, {"expected_pushes", r.pushes}, {"ms", r.ms}};
}

} // namespace lcnp
