// Experiment 2 (§4.2.2, Figs. 4-12, 4-13): mean pushes and mean pusher distance on sample tasks as k
// (points per edge) and l (directions per point) grow, and the choice the metrics make.
//
// The choice: the smallest action table (edges · k · l) whose success rate is within 5 points of
// the best and whose mean pushes and pusher distance are within 15 % of the best settings' — the
// thesis's trade of performance against the cost of keeping large tables.
#include "core/control/actions.h"
#include "core/experiment/batch.h"
#include "core/experiment/exp_common.h"
#include "core/scene/scene_io.h"

#include <algorithm>
#include <cstdio>
#include <limits>

namespace lcnp::exp {

ExperimentResult samplingParameters(const ExperimentOptions& o) {
  ExperimentResult r;
  const int seeds = seedsOr(o, 5, 2);
  const std::vector<int> ks = o.quick ? std::vector<int>{1, 2, 4} : std::vector<int>{1, 2, 3, 4, 5, 6};
  const std::vector<int> ls = o.quick ? std::vector<int>{1, 3, 5} : std::vector<int>{1, 3, 5, 7};
  // Sample tasks: the L-shape's free-space tasks of the open table (translation, rotation, both).
  BatchSpec spec;
  spec.scenes = {"open-table"};
  spec.tasks = o.quick ? "l-rotate" : "l-*";
  spec.seeds = seeds;
  spec.methods = {kMethodLcnp};
  spec.profile = o.profile;
  const Polygon L = loadShape("l-shape");
  struct Cell {
    int k, l, table;
    double success, pushes, distance;
  };
  std::vector<Cell> cells;
  for (int k : ks)
    for (int l : ls) {
      // One push length (the thesis's set: d = 2 cm held constant).
      spec.params = {{"k", k}, {"l", l}, {"push_levels", 1}};
      BatchRunOptions ro;
      ro.jobs = o.jobs;
      std::vector<BatchRow> rows = runUnits(batchUnits(enumerateCombos(spec)), spec, ro).rows;
      std::vector<double> p, d;
      int ok = 0;
      for (const BatchRow& row : rows) p.push_back(row.pushes), d.push_back(row.pusher_distance), ok += row.success;
      ActionSetParams ap;
      ap.length_levels = 1;  // as spec.params above
      ap.k = k;
      ap.l = l;
      Cell c{k, l, int(makeActionSet(L, ap).size()), rows.empty() ? 0.0 : double(ok) / double(rows.size()),
             statOf(p).mean, statOf(d).mean};
      cells.push_back(c);
      char line[160];
      std::snprintf(line, sizeof line, "k=%d l=%d: table %d, success %.2f, %.1f pushes, %.2f m", k, l, c.table,
                    c.success, c.pushes, c.distance);
      say(o, line);
    }
  double best_s = 0, best_p = std::numeric_limits<double>::infinity(), best_d = best_p;
  for (const Cell& c : cells) best_s = std::max(best_s, c.success);
  for (const Cell& c : cells)
    if (c.success >= best_s - 0.05) best_p = std::min(best_p, c.pushes), best_d = std::min(best_d, c.distance);
  const Cell* chosen = nullptr;
  for (const Cell& c : cells) {
    if (c.success < best_s - 0.05 || c.pushes > 1.15 * best_p || c.distance > 1.15 * best_d) continue;
    if (!chosen || c.table < chosen->table || (c.table == chosen->table && c.pushes < chosen->pushes)) chosen = &c;
  }
  Plot fp, fd;
  fp.title = "Mean pushes vs points per edge k (Fig. 4-12)";
  fd.title = "Mean pusher distance vs points per edge k (Fig. 4-13)";
  fp.x_label = fd.x_label = "k (points per edge)";
  fp.y_label = "mean pushes";
  fd.y_label = "mean pusher distance (m)";
  nlohmann::json grid = nlohmann::json::array();
  for (int l : ls) {
    PlotSeries sp, sd;
    sp.name = sd.name = "l = " + std::to_string(l);
    sp.style = sd.style = SeriesStyle::LineMarkers;
    for (const Cell& c : cells)
      if (c.l == l) sp.x.push_back(c.k), sp.y.push_back(c.pushes), sd.x.push_back(c.k), sd.y.push_back(c.distance);
    fp.series.push_back(sp);
    fd.series.push_back(sd);
  }
  for (const Cell& c : cells)
    grid.push_back({{"k", c.k}, {"l", c.l}, {"table_size", c.table}, {"success_rate", c.success},
                    {"mean_pushes", c.pushes}, {"mean_pusher_distance_m", c.distance}});
  savePlot(o, fp, "sampling_pushes", r.files);
  savePlot(o, fd, "sampling_distance", r.files);
  r.figures = {{"grid", grid}, {"seeds", seeds}, {"tasks", spec.tasks}, {"rule", "smallest table within 5 points of the best success rate and 15 % of the best mean pushes and distance"}};
  if (chosen) {
    r.figures["chosen"] = {{"k", chosen->k}, {"l", chosen->l}, {"table_size", chosen->table},
                           {"mean_pushes", chosen->pushes}, {"mean_pusher_distance_m", chosen->distance}};
    char h[200];
    std::snprintf(h, sizeof h, "the metrics choose k = %d, l = %d: %d actions for the L-shape (%.1f pushes, %.2f m)",
                  chosen->k, chosen->l, chosen->table, chosen->pushes, chosen->distance);
    r.headline = h;
  } else {
    r.headline = "no setting met the rule";
  }
  char ours[120] = "none met the rule";
  if (chosen) std::snprintf(ours, sizeof ours, "k = %d, l = %d (%d actions)", chosen->k, chosen->l, chosen->table);
  r.rows.push_back({"§4.2.2, Figs. 4-12, 4-13", "k and l the performance metrics choose (one push length)",
                    "k = 4, l = 5 (120 actions)", ours, seeds, ""});
  // The action set the profile runs with (k, l and the push lengths all count).
  const size_t actions = makeActionSet(L, controllerParamsOf(profileParams(o.profile)).actions).size();
  r.rows.push_back({"§4.2.2", "actions in the L-shape's table under the profile", "120", std::to_string(actions), 0, ""});
  return r;
}

} // namespace lcnp::exp
