// Experiment 1 (§4.2.2, Fig. 4-14): the free-space controller alone moves the L-shape from
// (40, 40, 0.8) and (40, 40, 1.57) to (0, 0, 0), x and y in cm and θ in rad, on an open table.
#include "core/experiment/batch.h"
#include "core/experiment/exp_common.h"
#include "core/scene/scene_io.h"
#include "core/session/session.h"

#include <cstdio>

namespace lcnp::exp {

namespace {

Scene openTable() {
  Scene s;
  s.name = "fig-4-14";
  s.description = "Open 1.2 m table centred on the origin, the L-shape alone (thesis Fig. 4-14).";
  s.workspace = {-0.6, -0.6, 0.6, 0.6};
  Object L;
  L.id = "L";
  L.shape = "l-shape";
  L.polygon = loadShape("l-shape");
  s.objects.push_back(L);
  for (double th : {0.8, 1.57}) {
    Task t;
    t.id = th < 1 ? "from-0.8" : "from-1.57";
    t.object = "L";
    t.start = {0.40, 0.40, th};
    t.goal = {0, 0, 0};
    s.tasks.push_back(t);
  }
  return s;
}

} // namespace

ExperimentResult freeSpaceController(const ExperimentOptions& o) {
  ExperimentResult r;
  const int seeds = seedsOr(o, 10, 2);
  const Scene scene = openTable();
  Session s;
  s.setScene(scene);
  s.setProfile(o.profile);
  s.setParams(methodParams(kMethodFreeSpace));  // the free-space controller as the thesis ran it
  Plot trace;
  trace.title = "Free-space controller: L-shape to (0, 0, 0) (Fig. 4-14)";
  trace.x_label = "x (cm)";
  trace.y_label = "y (cm)";
  trace.equal_aspect = true;
  Plot theta;
  theta.title = "Orientation along the run";
  theta.x_label = "push";
  theta.y_label = "theta (rad)";
  nlohmann::json runs = nlohmann::json::array();
  int ok = 0, total = 0;
  double pushes = 0;
  const Rgb3 colours[] = {{31, 119, 180}, {214, 39, 40}};
  for (size_t ti = 0; ti < scene.tasks.size(); ++ti) {
    const Task& t = scene.tasks[ti];
    s.selectTask(t.id);
    s.clearControllers();
    for (int seed = 1; seed <= seeds; ++seed) {
      s.setParam("seed", seed);
      s.reset();
      RunMetrics m = s.run();
      ++total;
      ok += m.success;
      pushes += m.steps;
      runs.push_back({{"task", t.id}, {"start", {40, 40, t.start.theta}}, {"seed", seed}, {"success", m.success},
                      {"pushes", m.steps}, {"pusher_distance_m", m.pusher_distance},
                      {"contexts", m.contexts_seen.size()}, {"final_error_mm", 1000 * m.final_position_error},
                      {"final_error_deg", radToDeg(m.final_theta_error)}});
      say(o, t.id + " seed " + std::to_string(seed) + ": " + (m.success ? "ok" : "FAILED") + ", " +
                 std::to_string(m.steps) + " pushes");
      if (seed == 1) {  // the trace of the first seed, as in the figure
        auto snap = s.snapshot();
        char name[64];
        std::snprintf(name, sizeof name, "from (40, 40, %.2f)", t.start.theta);
        PlotSeries tr = trailSeries(snap->trail, name, 100);
        tr.rgb = colours[ti];
        trace.series.push_back(tr);
        trace.series.push_back(outlineAt(scene.objects[0].polygon, t.start, "", colours[ti], 100));
        PlotSeries th;
        th.name = name;
        th.rgb = colours[ti];
        // Unwrapped, so a turn through 0 does not jump by 2π.
        double prev = snap->trail.empty() ? 0.0 : snap->trail[0].theta, acc = prev;
        for (size_t i = 0; i < snap->trail.size(); ++i) {
          acc += wrapPi(snap->trail[i].theta - prev);
          prev = snap->trail[i].theta;
          th.x.push_back(double(i));
          th.y.push_back(acc);
        }
        theta.series.push_back(th);
      }
    }
  }
  trace.series.push_back(outlineAt(scene.objects[0].polygon, {0, 0, 0}, "goal (0, 0, 0)", {44, 160, 44}, 100));
  savePlot(o, trace, "free_space_trace", r.files);
  savePlot(o, theta, "free_space_theta", r.files);
  r.figures = {{"runs", runs}, {"successes", ok}, {"total", total}, {"mean_pushes", total ? pushes / total : 0.0},
               {"seeds", seeds}};
  char h[200];
  std::snprintf(h, sizeof h, "free-space controller: %d/%d runs reach (0, 0, 0), mean %.1f pushes", ok, total,
                total ? pushes / total : 0.0);
  r.headline = h;
  char ours[120];
  std::snprintf(ours, sizeof ours, "%d/%d runs, mean %.1f pushes", ok, total, total ? pushes / total : 0.0);
  r.rows.push_back({"§4.2.2, Fig. 4-14", "free-space controller moves the L from (40, 40, 0.8) and (40, 40, 1.57) to (0, 0, 0)",
                    "both trails reach the goal", ours, seeds, ""});
  return r;
}

} // namespace lcnp::exp
