// Experiment 6 (§5.4, Figs. 5-10, 5-11): planar peg-in-hole by pushing, over 20 seeds: success rate
// and pushes, the trace of one run, and pushes per segment (the thesis found the segments near the
// entry to the hole the slowest).
#include "core/experiment/batch.h"
#include "core/experiment/exp_common.h"
#include "core/session/session.h"

#include <cstdio>

namespace lcnp::exp {

ExperimentResult pegInHole(const ExperimentOptions& o) {
  ExperimentResult r;
  BatchSpec spec;
  spec.scenes = {"peg-in-hole"};
  spec.tasks = "insert";
  spec.seeds = seedsOr(o, 20, 4);
  spec.methods = {kMethodLcnp};
  spec.profile = o.profile;
  BatchRunOptions ro;
  ro.jobs = o.jobs;
  std::vector<BatchRow> rows = runUnits(batchUnits(enumerateCombos(spec)), spec, ro).rows;
  std::vector<double> pushes, dist;
  int ok = 0;
  for (const BatchRow& x : rows) pushes.push_back(x.pushes), dist.push_back(x.pusher_distance), ok += x.success;
  const Stat p = statOf(pushes), d = statOf(dist);

  // The trace of seed 1 (the same run as the batch's first row: a fresh library, seed 1).
  Session s;
  s.loadScene("peg-in-hole");
  s.selectTask("insert");
  s.setProfile(o.profile);
  s.setParam("seed", 1);
  RunMetrics m = s.run();
  auto snap = s.snapshot();
  Plot trace;
  trace.title = "Planar peg-in-hole by pushing, seed 1 (Figs. 5-10, 5-11)";
  trace.x_label = "x (m)";
  trace.y_label = "y (m)";
  trace.equal_aspect = true;
  trace.series = sceneSeries(*snap->scene);
  PlotSeries tr = trailSeries(snap->trail, "peg centre (true pose)");
  tr.rgb = Rgb3{31, 119, 180};
  trace.series.push_back(tr);
  const size_t n = snap->trail.size();
  for (size_t i = 0; i < n; i += std::max<size_t>(1, n / 6))
    trace.series.push_back(outlineAt(snap->object, snap->trail[i], i == 0 ? "peg every few pushes" : "", {255, 127, 14}));
  if (n) trace.series.push_back(outlineAt(snap->object, snap->trail.back(), "final pose", {44, 160, 44}));
  savePlot(o, trace, "peg_in_hole_trace", r.files);
  // Pushes per nominal segment of that run: where the time goes.
  Plot seg;
  seg.title = "Pushes per path segment, seed 1";
  seg.x_label = "segment (in order of execution)";
  seg.y_label = "pushes";
  PlotSeries sb;
  sb.name = "pushes";
  sb.style = SeriesStyle::Bars;
  nlohmann::json segs = nlohmann::json::array();
  for (size_t i = 0; i < m.segments.size(); ++i) {
    seg.categories.push_back(std::to_string(i));
    sb.x.push_back(double(i));
    sb.y.push_back(m.segments[i].steps);
    segs.push_back({{"segment", m.segments[i].index}, {"plan", m.segments[i].plan}, {"pushes", m.segments[i].steps},
                    {"completed", m.segments[i].completed}});
  }
  seg.series = {sb};
  savePlot(o, seg, "peg_in_hole_segments", r.files);
  // Pushes per seed.
  Plot per;
  per.title = "Peg-in-hole: pushes per seed";
  per.x_label = "seed";
  per.y_label = "pushes";
  PlotSeries ps, fs;
  ps.name = "succeeded";
  fs.name = "failed";
  ps.style = fs.style = SeriesStyle::Bars;
  fs.rgb = Rgb3{214, 39, 40};
  for (const BatchRow& x : rows) {
    per.categories.push_back(std::to_string(x.combo.seed));
    (x.success ? ps : fs).x.push_back(double(x.combo.seed - 1));
    (x.success ? ps : fs).y.push_back(x.pushes);
  }
  per.series = {ps, fs};
  savePlot(o, per, "peg_in_hole_pushes", r.files);
  nlohmann::json runs = nlohmann::json::array();
  for (const BatchRow& x : rows)
    runs.push_back({{"seed", x.combo.seed}, {"success", x.success}, {"pushes", x.pushes},
                    {"pusher_distance_m", x.pusher_distance}, {"contexts", x.contexts}, {"replans", x.replans}});
  r.figures = {{"seeds", spec.seeds},          {"successes", ok},
               {"success_rate", rows.empty() ? 0.0 : double(ok) / double(rows.size())},
               {"pushes", {{"mean", p.mean}, {"median", p.median}}},
               {"pusher_distance_m", {{"mean", d.mean}, {"median", d.median}}},
               {"runs", runs},                {"trace_run", {{"seed", 1}, {"success", m.success}, {"pushes", m.steps}, {"segments", segs}}}};
  char h[200];
  std::snprintf(h, sizeof h, "peg-in-hole: %d/%zu seeds succeed, pushes mean %.1f median %.1f, pusher distance mean %.2f m",
                ok, rows.size(), p.mean, p.median, d.mean);
  r.headline = h;
  char ours[120];
  std::snprintf(ours, sizeof ours, "%d/%zu seeds, median %.0f pushes", ok, rows.size(), p.median);
  r.rows.push_back({"§5.4, Figs. 5-10, 5-11", "planar peg-in-hole by pushing", "the peg goes in (one run shown)", ours, spec.seeds, ""});
  return r;
}

} // namespace lcnp::exp
