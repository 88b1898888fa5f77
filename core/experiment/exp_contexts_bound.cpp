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
#include "core/session/params.h"
#include "core/session/profiles.h"

#include <cmath>
#include <algorithm>
#include <cstdio>
#include <map>
#include <set>

namespace lcnp::exp {

ExperimentResult contextsBound(const ExperimentOptions& o) {
  ExperimentResult r;
  BatchSpec spec;
  spec.seeds = seedsOr(o, 3, 1);
  spec.methods = {kMethodLcnp};
  spec.profile = o.profile;
  // A deterministic sample of the library: the first 3 tasks of each label in each scene.
  const std::vector<std::pair<std::string, std::string>> sample =
      o.quick ? librarySample(1, {"wall-sequence"}) : librarySample(3);
  const std::vector<BatchCombo> combos = sampleCombos(spec, sample);
  BatchRunOptions ro;
  ro.jobs = o.jobs;
  const std::vector<BatchRow> rows = runUnits(batchUnits(combos), spec, ro).rows;
  std::vector<double> per_run;
  for (const BatchRow& b : rows) per_run.push_back(b.contexts);
  const Stat st = statOf(per_run);
  const double max_run = per_run.empty() ? 0 : *std::max_element(per_run.begin(), per_run.end());
  // The C-space side: every free cell's context, and the cells within one cell of each planned path,
  // on the profile's grid (one C-space per scene and object).
  nlohmann::json per_task = nlohmann::json::array();
  std::vector<double> in_cspace, near_path;
  std::string loaded;
  Scene scene;
  std::map<std::string, std::pair<OccupancyGrid, size_t>> grids;  // object -> grid, distinct free-cell contexts
  for (const auto& [name, task_id] : sample) {
    if (name != loaded) scene = loadScene(resolveScenePath(name)), loaded = name, grids.clear();
    const Task& t = *scene.findTask(task_id);
    const Object* obj = scene.findObject(t.object);
    if (!obj) continue;
    const GridSpec g = gridSpecOf(profileParams(o.profile, &scene), scene.workspace);
    auto it = grids.find(obj->id);
    if (it == grids.end()) {
      OccupancyGrid grid = buildOccupancy(obj->polygon, obstaclePolygons(scene.obstacles), g);
      std::set<int> all;
      for (size_t i = 0; i < grid.occ.size(); ++i)
        if (!grid.occ[i]) all.insert(grid.context(g.cellOfIndex(i)));
      it = grids.emplace(obj->id, std::make_pair(std::move(grid), all.size())).first;
    }
    const OccupancyGrid& grid = it->second.first;
    std::set<int> tube;
    const PlannedPath p = planPath(grid, t.start, t.goal);
    for (const Cell& c : p.cells)
      for (int dk = -1; dk <= 1; ++dk)
        for (int dj = -1; dj <= 1; ++dj)
          for (int di = -1; di <= 1; ++di) {
            Cell n{c.i + di, c.j + dj, ((c.k + dk) % g.nt + g.nt) % g.nt};
            if (g.inRange(n) && !grid.occupied(n)) tube.insert(grid.context(n));
          }
    in_cspace.push_back(double(it->second.second));
    near_path.push_back(double(tube.size()));
    per_task.push_back({{"task", name + "/" + t.id}, {"label", t.label}, {"cspace_contexts", it->second.second},
                        {"path_tube_contexts", tube.size()}, {"path_found", p.found}});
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
                    spec.seeds, std::to_string(rows.size()) + " runs over " + std::to_string(sample.size()) +
                        " library tasks (the first 3 of each label in each scene)"});
  std::snprintf(ours, sizeof ours, "median %.0f in the C-space, %.0f next to the path", sc.median, sp.median);
  r.rows.push_back({"§4.2.6", "distinct contexts of the free cells (of 2^{2n} = 64)", "many cannot arise (no number)", ours, 0, ""});
  return r;
}

} // namespace lcnp::exp
