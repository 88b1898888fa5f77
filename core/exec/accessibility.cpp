#include "core/exec/accessibility.h"
#include "core/util/error.h"

#include <algorithm>

namespace lcnp {

namespace {
int directionBetween(const GridSpec& sp, Cell a, Cell b) {
  for (int d = 0; d < 6; ++d)
    if (sp.neighbour(a, d) == b) return d;
  return -1;
}
} // namespace

CellAccess cellAccess(const OccupancyGrid& grid, ControllerLibrary& library, const SeededWorldFactory& world, Cell from,
                      Cell to, const EngineParams& params, const AccessOptions& opt) {
  const GridSpec& sp = grid.spec;
  CellAccess a;
  a.from = from;
  a.to = to;
  a.dir = directionBetween(sp, from, to);
  const Pose2 target = sp.cellCentre(to);
  const double standoff = library.params().actions.standoff;
  double pushes_sum = 0;
  for (int t = 0; t < opt.trials; ++t) {
    std::shared_ptr<World> w = world(opt.first_seed + uint64_t(t));
    auto* sim = dynamic_cast<SimWorld*>(w.get());
    if (!sim) throw InputError("", "", "the accessibility check needs a simulated world");
    sim->setPose(sp.cellCentre(from));
    bool reached = false, within = true;
    int pushes = 0;
    for (;; ++pushes) {
      const auto truth = w->truePose();
      const auto tc = sp.cellOf(*truth);
      if (tc && *tc == to) {
        reached = true;
        break;
      }
      if (!tc || (*tc != from)) within = false;
      if (pushes >= opt.max_pushes) break;
      const Pose2 z = w->sense();
      const Cell c = grid.nearestFree(z).value_or(from);
      const uint8_t ctx = params.free_space_only ? 0 : grid.context(c);
      LocalController& ctrl = library.get(ctx, ctx == 0 ? z : sp.cellCentre(c));
      if (ctrl.table.size() == 0) break;
      SelectionFilter f = params.filter;
      f.feasible = [&](const TableEntry& e) { return !w->refuses(toTableFrame(library.actions()[e.action], z, standoff)); };
      const Selection s = ctrl.table.select(relative(z, target), params.metric, f, params.min_gain);
      if (s.entry < 0) break;  // stuck: nothing brings it nearer
      w->act(toTableFrame(library.actions()[ctrl.table.entries()[s.entry].action], z, standoff));
    }
    ++a.trials;
    if (reached) {
      ++a.reached;
      a.within += within;
      pushes_sum += pushes;
    }
  }
  a.mean_pushes = a.reached ? pushes_sum / a.reached : 0.0;
  a.accessible = a.trials > 0 && a.reached >= opt.min_reached * a.trials;
  return a;
}

std::vector<Cell> AccessReport::inaccessibleCells() const {
  std::vector<Cell> out;
  for (const CellAccess& p : pairs)
    if (!p.accessible && std::find(out.begin(), out.end(), p.from) == out.end()) out.push_back(p.from);
  return out;
}

AccessReport troubleAccess(const OccupancyGrid& grid, ControllerLibrary& library, const SeededWorldFactory& world,
                           const PlannedPath& path, const std::vector<int>& trouble, const EngineParams& params,
                           const AccessOptions& opt) {
  AccessReport r;
  for (int t : trouble) {
    if (t < 0 || size_t(t) + 1 >= path.waypoints.size()) continue;
    const std::vector<Cell> cells = segmentCells(path, size_t(t));
    for (size_t i = 0; i + 1 < cells.size(); ++i) {
      r.pairs.push_back(cellAccess(grid, library, world, cells[i], cells[i + 1], params, opt));
      r.accessible += r.pairs.back().accessible;
    }
  }
  return r;
}

AccessReport neighbourAccess(const OccupancyGrid& grid, ControllerLibrary& library, const SeededWorldFactory& world,
                             const std::vector<Cell>& cells, const EngineParams& params, const AccessOptions& opt) {
  AccessReport r;
  for (Cell c : cells)
    for (int d = 0; d < 6; ++d) {
      const Cell n = grid.spec.neighbour(c, d);
      if (!grid.spec.inRange(n) || grid.occupied(n)) continue;
      r.pairs.push_back(cellAccess(grid, library, world, c, n, params, opt));
      r.accessible += r.pairs.back().accessible;
    }
  return r;
}

nlohmann::json toJson(const AccessReport& r, bool with_pairs) {
  int within = 0, reached = 0, trials = 0;
  for (const CellAccess& p : r.pairs) within += p.within, reached += p.reached, trials += p.trials;
  nlohmann::json j = {{"pairs", r.pairs.size()}, {"accessible", r.accessible}, {"fraction", r.fraction()},
                      {"trials", trials}, {"reached", reached}, {"within_cells", within}};
  if (with_pairs) {
    nlohmann::json a = nlohmann::json::array();
    for (const CellAccess& p : r.pairs)
      a.push_back({{"from", {p.from.i, p.from.j, p.from.k}}, {"to", {p.to.i, p.to.j, p.to.k}}, {"dir", p.dir},
                   {"reached", p.reached}, {"trials", p.trials}, {"within", p.within}, {"mean_pushes", p.mean_pushes},
                   {"accessible", p.accessible}});
    j["list"] = a;
  }
  return j;
}

} // namespace lcnp
