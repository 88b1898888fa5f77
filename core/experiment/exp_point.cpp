// The chapter-1 point robot (§1.2, Fig. 1-17): LCNP's local controllers around the two-segment
// nominal path against the plain map (ControlMap0 everywhere), under the x sensing error of eight
// hole widths, the random local context error and a 10 % control error. Reported: success within a
// budget of actions over seeds, success against the budget, and against the sensing error.
#include "core/experiment/exp_common.h"
#include "core/experiment/point_plot.h"

#include <cmath>
#include <cstdio>
#include <tuple>

namespace lcnp {

Plot pointTracePlot(const PointScene& scene, const std::vector<PointRun>& runs, const std::string& title) {
  Plot p;
  p.title = title;
  p.x_label = "x (hole widths)";
  p.y_label = "y";
  p.equal_aspect = true;
  PlotSeries floor;
  floor.name = "floor and hole";
  floor.style = SeriesStyle::Polygon;
  floor.rgb = Rgb3{150, 150, 150};
  for (const auto& v : scene.outline()) floor.x.push_back(v[0]), floor.y.push_back(v[1]);
  p.series.push_back(floor);
  PlotSeries circle;  // Fig. 1-17's circle: the start's uncertainty
  circle.name = "start uncertainty";
  circle.rgb = Rgb3{255, 127, 14};
  for (int a = 0; a <= 48; ++a) {
    circle.x.push_back(scene.start.x + scene.start_radius * std::cos(a * M_PI / 24));
    circle.y.push_back(scene.start.y + scene.start_radius * std::sin(a * M_PI / 24));
  }
  p.series.push_back(circle);
  for (size_t i = 0; i < runs.size(); ++i) {
    PlotSeries t;
    t.name = "seed " + std::to_string(i + 1) + (runs[i].success ? "" : " (failed)");
    t.style = SeriesStyle::Line;
    for (LatticePoint q : runs[i].trail) t.x.push_back(q.x), t.y.push_back(q.y);
    p.series.push_back(t);
  }
  p.x_range = std::array<double, 2>{double(scene.start.x - scene.start_radius - 2), 12.0};
  p.y_range = std::array<double, 2>{-scene.hole_depth - 2.0, double(scene.start.y + scene.start_radius + 2)};
  return p;
}

std::string pointTraceTitle(PointMethod m) {
  switch (m) {
    case PointMethod::Lcnp: return "Nominal path with local controllers (Fig. 1-17)";
    case PointMethod::PlainMap: return "The plain map (ControlMap0) on the same path";
    case PointMethod::Behaviours: return "Behaviours MoveDown, MoveRight, MoveUpAndRight (Figs. 1-8, 1-9)";
    case PointMethod::MoveDownRight: return "Behaviours MoveDown, MoveRight alone (Fig. 1-8)";
  }
  return "";
}

} // namespace lcnp

namespace lcnp::exp {

ExperimentResult pointRobot(const ExperimentOptions& o) {
  ExperimentResult r;
  // The lattice point robot has its own errors and budget (PointRunOptions), none of the pushing
  // parameters a profile sets.
  const std::string kPointProfileNote =
      sameUnderEveryProfile("the chapter-1 point robot on its lattice has no pushing parameters (its sensing, "
                            "context and control errors are Fig. 1-17's)");
  const PointScene scene;
  const int seeds = seedsOr(o, 500, 100);
  PointRunOptions base;  // the thesis's errors, a budget of 60 actions
  auto summary = [&](const PointScene& sc, PointRunOptions opt, PointMethod m) {
    opt.method = m;
    return summarizePointRuns(runPointSeeds(sc, opt, seeds));
  };
  // LCNP, the plain map and the behaviours of §1.2.3 (Figs. 1-8, 1-9) on Fig. 1-3's scene.
  auto all = [&](PointRunOptions opt) {
    return std::tuple{summary(scene, opt, PointMethod::Lcnp), summary(scene, opt, PointMethod::PlainMap),
                      summary(scene, opt, PointMethod::Behaviours)};
  };
  const auto [lcnp, plain, behave] = all(base);
  // Fig. 1-4b: MoveDown and MoveRight alone against the set with MoveUpAndRight (§1.2.3), with Blocked
  // exact as in §1.2.3's illustration, and under Fig. 1-17's random context error.
  const PointScene step = fig14bScene();
  PointRunOptions exact = base;
  exact.errors.context_error = false;
  const PointSummary flat_two = summary(scene, exact, PointMethod::MoveDownRight),
                     step_two = summary(step, exact, PointMethod::MoveDownRight),
                     step_three = summary(step, exact, PointMethod::Behaviours),
                     noisy_two = summary(scene, base, PointMethod::MoveDownRight),
                     noisy_step_three = summary(step, base, PointMethod::Behaviours);
  say(o, "budget " + std::to_string(base.max_steps) + ": lcnp " + std::to_string(lcnp.successRate()) + ", plain map " +
             std::to_string(plain.successRate()));
  // Success against the budget.
  Plot budget;
  budget.title = "Point robot: success within a budget of actions (Fig. 1-17 setting)";
  budget.x_label = "actions allowed";
  budget.y_label = "success rate";
  budget.y_range = std::array<double, 2>{0, 1.05};
  PlotSeries bl, bp, bb;
  bl.name = "LCNP (local controllers)";
  bp.name = "plain map (ControlMap0)";
  bb.name = "behaviours (Figs. 1-8, 1-9)";
  bl.style = bp.style = bb.style = SeriesStyle::LineMarkers;
  nlohmann::json by_budget = nlohmann::json::array();
  for (int b : {20, 30, 40, 60, 80, 100, 150, 200, 300, 400}) {
    PointRunOptions opt = base;
    opt.max_steps = b;
    const auto [a, c, h] = all(opt);
    bl.x.push_back(b), bl.y.push_back(a.successRate());
    bp.x.push_back(b), bp.y.push_back(c.successRate());
    bb.x.push_back(b), bb.y.push_back(h.successRate());
    by_budget.push_back({{"budget", b}, {"lcnp", toJson(a)}, {"plain_map", toJson(c)}, {"behaviours", toJson(h)}});
  }
  budget.series = {bl, bp, bb};
  savePlot(o, budget, "point_budget", r.files);
  // Success against the sensing error (in hole widths), at the budget.
  Plot err;
  err.title = "Point robot: success within 60 actions vs x sensing error";
  err.x_label = "sensing error (hole widths)";
  err.y_label = "success rate";
  err.y_range = std::array<double, 2>{0, 1.05};
  PlotSeries el = bl, ep = bp, eb = bb;
  el.x.clear(), el.y.clear(), ep.x.clear(), ep.y.clear(), eb.x.clear(), eb.y.clear();
  nlohmann::json by_error = nlohmann::json::array();
  for (double e : {0.0, 1.0, 2.0, 4.0, 8.0, 12.0, 16.0}) {
    PointRunOptions opt = base;
    opt.errors.position_error = e * scene.hole_width;
    const auto [a, c, h] = all(opt);
    el.x.push_back(e), el.y.push_back(a.successRate());
    ep.x.push_back(e), ep.y.push_back(c.successRate());
    eb.x.push_back(e), eb.y.push_back(h.successRate());
    by_error.push_back({{"position_error", e}, {"lcnp", toJson(a)}, {"plain_map", toJson(c)}, {"behaviours", toJson(h)}});
  }
  err.series = {el, ep, eb};
  savePlot(o, err, "point_sensing_error", r.files);
  // Fig. 1-17: traces of the local controllers, and the plain map's for comparison.
  PointRunOptions t = base;
  t.method = PointMethod::Lcnp;
  savePlot(o, pointTracePlot(scene, runPointSeeds(scene, t, 6), "Nominal path with local controllers (Fig. 1-17)"),
           "point_traces_lcnp", r.files);
  t.method = PointMethod::PlainMap;
  savePlot(o, pointTracePlot(scene, runPointSeeds(scene, t, 6), "The plain map (ControlMap0) on the same path"),
           "point_traces_plain", r.files);
  for (PointMethod m : {PointMethod::MoveDownRight, PointMethod::Behaviours}) {
    t.method = m;
    savePlot(o, pointTracePlot(step, runPointSeeds(step, t, 6), pointTraceTitle(m) + " on Fig. 1-4b's step"),
             std::string("point_traces_fig1_4b_") + pointMethodName(m), r.files);
  }
  r.figures = {{"scene", toJson(scene)},
               {"seeds", seeds},
               {"budget", base.max_steps},
               {"errors", {{"position_error", base.errors.position_error}, {"context_error", base.errors.context_error},
                           {"control_error", base.errors.control_error}}},
               {"lcnp", toJson(lcnp)},
               {"plain_map", toJson(plain)},
               {"behaviours", toJson(behave)},
               {"behaviours_exact_blocked",
                {{"fig1_3_move_down_right", toJson(flat_two)},
                 {"fig1_4b_move_down_right", toJson(step_two)},
                 {"fig1_4b_behaviours", toJson(step_three)}}},
               {"behaviours_context_error",
                {{"fig1_3_move_down_right", toJson(noisy_two)}, {"fig1_4b_behaviours", toJson(noisy_step_three)}}},
               {"fig1_4b_scene", toJson(step)},
               {"by_budget", by_budget},
               {"by_sensing_error", by_error}};
  char h[300];
  std::snprintf(h, sizeof h,
                "within %d actions, sensing error 8 hole widths: LCNP %.2f (median %.0f actions), plain map %.2f "
                "(median %.0f), behaviours %.2f over %d seeds",
                base.max_steps, lcnp.successRate(), lcnp.median_steps_success, plain.successRate(),
                plain.median_steps_success, behave.successRate(), seeds);
  r.headline = h;
  char ours[200];
  std::snprintf(ours, sizeof ours, "LCNP %.2f, plain map %.2f, behaviours %.2f", lcnp.successRate(), plain.successRate(),
                behave.successRate());
  r.rows.push_back({"§1.2, Fig. 1-17", "success within 60 actions, x sensing error 8 × hole width, random context error",
                    "LCNP traces reach the hole (no rate given)", ours, seeds,
                    withNote("the plain map also gets in given time, dithered by the sensing noise (see point_budget)",
                             kPointProfileNote)});
  std::snprintf(ours, sizeof ours, "LCNP %.0f, plain map %.0f", lcnp.median_steps_success, plain.median_steps_success);
  r.rows.push_back({"§1.2, Fig. 1-17", "median actions to the hole (successful runs)", "not given", ours, seeds,
                    kPointProfileNote});
  char note[300];
  std::snprintf(note, sizeof note,
                "Blocked exact as in §1.2.3, 10 %% control error; Fig. 1-4b read as a step two points high (the drawing "
                "is not in the text). With Fig. 1-17's random context error: MoveDown+MoveRight %.2f on Fig. 1-3, all "
                "three %.2f on Fig. 1-4b (a misread Blocked above the hole sends MoveRight past it)",
                noisy_two.successRate(), noisy_step_three.successRate());
  std::snprintf(ours, sizeof ours, "Fig. 1-3: MoveDown+MoveRight %.2f; Fig. 1-4b: MoveDown+MoveRight %.2f, with MoveUpAndRight %.2f",
                flat_two.successRate(), step_two.successRate(), step_three.successRate());
  r.rows.push_back({"§1.2.3, Figs. 1-8, 1-9", "behaviours in the hole within 60 actions, Fig. 1-3 and Fig. 1-4b's step",
                    "MoveDown, MoveRight accomplish the task; Fig. 1-4b needs the added MoveUpAndRight", ours, seeds,
                    withNote(note, kPointProfileNote)});
  return r;
}

} // namespace lcnp::exp
