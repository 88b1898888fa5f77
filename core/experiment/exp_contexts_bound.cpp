// The number of contexts (§4.2.6): with orthogonal neighbours a cell of an n-dimensional C-space has
// one of 2^{2n} contexts (64 for n = 3); the thesis reports that the contexts met in its runs "rarely
// exceeded O(2^{n/2})" (about 3). Measured over the library: distinct contexts per LCNP run, and the
// distinct contexts of every free cell of each (object, scene) C-space and of the cells next to each
// task's planned path.
#include "core/cspace/cspace.h"
#include "core/experiment/batch.h"
#include "core/experiment/exp_common.h"
#include "core/plan/planner.h"
#include "core/scene/scene_io.h"

#include <cmath>
#include <cstdio>
#include <set>

namespace lcnp::exp {

ExperimentResult contextsBound(const ExperimentOptions& o) {
  ExperimentResult r;
  BatchSpec spec;
  spec.seeds = seedsOr(o, 3, 1);
  spec.methods = {kMethodLcnp};
  for (const std::string& e : listEnvironments()) spec.scenes.push_back(e);
  if (o.quick) spec.scenes = {"wall-sequence"};
  BatchRunOptions ro;
  ro.jobs = o.jobs;
  const std::vector<BatchRow> rows = runUnits(batchUnits(enumerateCombos(spec)), spec, ro).rows;
  std::vector<double> per_run;
  for (const BatchRow& b : rows) per_run.push_back(b.contexts);
  const Stat st = statOf(per_run);
  const double max_run = per_run.empty() ? 0 : *std::max_element(per_run.begin(), per_run.end());
  // The C-space side: every free cell's context, and the cells within one cell of each planned path.
  nlohmann::json per_task = nlohmann::json::array();
  std::vector<double> in_cspace, near_path;
  for (const std::string& name : spec.scenes) {
    const Scene sc = loadScene(resolveScenePath(name));
    for (const Task& t : sc.tasks) {
      const Object* obj = sc.findObject(t.object);
      if (!obj) continue;
      GridSpec g{sc.grid.nx, sc.grid.ny, sc.grid.nt, sc.workspace};
      const OccupancyGrid grid = buildOccupancy(obj->polygon, obstaclePolygons(sc.obstacles), g);
      std::set<int> all, tube;
      for (size_t i = 0; i < grid.occ.size(); ++i)
        if (!grid.occ[i]) all.insert(grid.context(g.cellOfIndex(i)));
      const PlannedPath p = planPath(grid, t.start, t.goal);
      for (const Cell& c : p.cells)
        for (int dk = -1; dk <= 1; ++dk)
          for (int dj = -1; dj <= 1; ++dj)
            for (int di = -1; di <= 1; ++di) {
              Cell n{c.i + di, c.j + dj, ((c.k + dk) % g.nt + g.nt) % g.nt};
              if (g.inRange(n) && !grid.occupied(n)) tube.insert(grid.context(n));
            }
      in_cspace.push_back(double(all.size()));
      near_path.push_back(double(tube.size()));
      per_task.push_back({{"task", name + "/" + t.id}, {"cspace_contexts", all.size()}, {"path_tube_contexts", tube.size()},
                          {"path_found", p.found}});
    }
  }
  const Stat sc = statOf(in_cspace), sp = statOf(near_path);
  const double bound = std::pow(2.0, 1.5);  // 2^{n/2}, n = 3
  Plot h;
  h.title = "Contexts per LCNP run over the library (sec. 4.2.6)";
  h.x_label = "distinct contexts met in a run";
  h.y_label = "runs";
  PlotSeries bars;
  bars.name = "runs";
  bars.style = SeriesStyle::Bars;
  std::map<int, int> hist;
  for (double v : per_run) ++hist[int(v)];
  for (const auto& [k, n] : hist) {
    h.categories.push_back(std::to_string(k));
    bars.x.push_back(double(h.categories.size() - 1));
    bars.y.push_back(n);
  }
  h.series = {bars};
  savePlot(o, h, "contexts_per_run", r.files);
  r.figures = {{"runs", rows.size()}, {"contexts_per_run", {{"mean", st.mean}, {"median", st.median}, {"max", max_run}}},
               {"cspace_contexts", {{"mean", sc.mean}, {"median", sc.median}}},
               {"path_tube_contexts", {{"mean", sp.mean}, {"median", sp.median}}},
               {"bound_2_pow_n_over_2", bound}, {"possible_2_pow_2n", 64}, {"tasks", per_task}, {"seeds", spec.seeds}};
  char b[300];
  std::snprintf(b, sizeof b,
                "contexts per run: median %.0f, mean %.1f, max %.0f over %zu runs (2^(n/2) = %.1f, 2^(2n) = 64); distinct in "
                "the C-space: median %.0f; next to the planned path: median %.0f",
                st.median, st.mean, max_run, rows.size(), bound, sc.median, sp.median);
  r.headline = b;
  char ours[200];
  std::snprintf(ours, sizeof ours, "median %.0f, max %.0f per run", st.median, max_run);
  r.rows.push_back({"§4.2.6", "distinct contexts met per LCNP run (n = 3)", "rarely exceeded O(2^{n/2}), about 3", ours,
                    spec.seeds, std::to_string(rows.size()) + " runs over the library's tasks"});
  std::snprintf(ours, sizeof ours, "median %.0f in the C-space, %.0f next to the path", sc.median, sp.median);
  r.rows.push_back({"§4.2.6", "distinct contexts of the free cells (of 2^{2n} = 64)", "many cannot arise (no number)", ours, 0, ""});
  return r;
}

} // namespace lcnp::exp
