// Experiment 4 (§4.2.6, Fig. 4-32): the L-shape is pushed past a sequence of similar walls, one
// task per wall, keeping the controllers it learns. The count of new contexts per wall falls to
// about zero after a few walls: the later walls only meet contexts already learned.
//
// The walls are the library's wall-sequence scene (Fig. 4-31) continued: walls 0.1143 m apart,
// alternately from the bottom and from the top edge, each leaving a 0.127 m gap.
#include "core/experiment/exp_common.h"
#include "core/scene/scene_io.h"
#include "core/session/session.h"

#include <cmath>
#include <cstdio>

namespace lcnp::exp {

namespace {

constexpr double kSpacing = 0.1143, kHeight = 0.4572, kBorder = 0.0127, kWallLen = 0.3048, kMidY = 0.2286;

Obstacle wallObstacle(const std::string& id, Vec2 a, Vec2 b, double thickness) {
  Obstacle o;
  o.id = id;
  o.wall = Wall{a, b, thickness};
  o.polygon.outer = wallRectangle(a, b, thickness);
  return o;
}

} // namespace

Scene wallSequenceScene(int walls) {
  Scene s;
  s.name = "wall-sequence-" + std::to_string(walls);
  s.description = "Walls in a row (thesis Figs. 4-31, 4-32), one task past each.";
  const double W = kSpacing * (walls + 1);
  s.workspace = {0, 0, W, kHeight};
  s.grid = {int(std::lround(128 * W / kHeight)), 128, 60};
  const double h = kBorder / 2;
  s.obstacles.push_back(wallObstacle("border-bottom", {0, h}, {W, h}, kBorder));
  s.obstacles.push_back(wallObstacle("border-top", {0, kHeight - h}, {W, kHeight - h}, kBorder));
  s.obstacles.push_back(wallObstacle("border-left", {h, 0}, {h, kHeight}, kBorder));
  s.obstacles.push_back(wallObstacle("border-right", {W - h, 0}, {W - h, kHeight}, kBorder));
  for (int i = 1; i <= walls; ++i) {
    const double x = kSpacing * i;
    const bool from_bottom = i % 2 == 1;
    Vec2 a{x, from_bottom ? kBorder : kHeight - kBorder};
    Vec2 b{x, from_bottom ? kBorder + kWallLen : kHeight - kBorder - kWallLen};
    s.obstacles.push_back(wallObstacle("wall-" + std::to_string(i), a, b, kBorder));
  }
  Object L;
  L.id = "L";
  L.shape = "l-shape";
  L.polygon = loadShape("l-shape");
  s.objects.push_back(L);
  const double th = M_PI / 2;
  Pose2 at{0.0635, kMidY, th};
  for (int i = 1; i <= walls; ++i) {
    Task t;
    t.id = "wall-" + std::to_string(i);
    t.object = "L";
    t.start = at;
    t.goal = {kSpacing * i + kSpacing / 2, kMidY, th};
    s.tasks.push_back(t);
    at = t.goal;
  }
  return s;
}

ExperimentResult newContexts(const ExperimentOptions& o) {
  ExperimentResult r;
  const int walls = o.quick ? 6 : 8;
  const int trials = seedsOr(o, 5, 2);
  const Scene scene = wallSequenceScene(walls);
  Session s;
  s.setScene(scene);
  s.setProfile(o.profile);
  std::vector<double> mean_new(size_t(walls), 0.0);
  std::vector<int> first_cumulative;
  nlohmann::json per_trial = nlohmann::json::array();
  int ok = 0, runs = 0;
  for (int trial = 1; trial <= trials; ++trial) {
    s.clearControllers();
    nlohmann::json t = nlohmann::json::array();
    for (int i = 0; i < walls; ++i) {
      s.selectTask(scene.tasks[size_t(i)].id);
      s.setParam("seed", 1000 * trial + i);
      s.reset();
      RunMetrics m = s.run();
      ++runs;
      ok += m.success;
      const int total = int(s.snapshot()->controllers_built.size());
      mean_new[size_t(i)] += double(m.controllers_built) / trials;
      if (trial == 1) first_cumulative.push_back(total);
      t.push_back({{"wall", i + 1}, {"new_contexts", m.controllers_built}, {"controllers", total},
                   {"success", m.success}, {"pushes", m.steps}});
      say(o, "trial " + std::to_string(trial) + " wall " + std::to_string(i + 1) + ": " +
                 std::to_string(m.controllers_built) + " new contexts, " + std::to_string(total) + " in all" +
                 (m.success ? "" : " (run failed: " + m.failure + ")"));
    }
    per_trial.push_back(t);
  }
  Plot p;
  p.title = "New contexts vs wall number (Fig. 4-32)";
  p.x_label = "wall";
  p.y_label = "contexts";
  PlotSeries bars, cum;
  bars.name = "new contexts (mean of " + std::to_string(trials) + ")";
  bars.style = SeriesStyle::Bars;
  cum.name = "controllers in the library (trial 1)";
  cum.style = SeriesStyle::LineMarkers;
  for (int i = 0; i < walls; ++i) {
    p.categories.push_back(std::to_string(i + 1));
    bars.x.push_back(i);
    bars.y.push_back(mean_new[size_t(i)]);
    cum.x.push_back(i);
    cum.y.push_back(first_cumulative[size_t(i)]);
  }
  p.series = {bars, cum};
  savePlot(o, p, "new_contexts", r.files);
  double after3 = 0;
  for (int i = 3; i < walls; ++i) after3 += mean_new[size_t(i)];
  after3 /= std::max(1, walls - 3);
  r.figures = {{"walls", walls},         {"trials", trials},         {"mean_new_contexts", mean_new},
               {"controllers_trial1", first_cumulative}, {"mean_new_after_wall_3", after3},
               {"successes", ok},        {"runs", runs},             {"per_trial", per_trial}};
  char h[240];
  std::snprintf(h, sizeof h,
                "new contexts per wall %.1f, %.1f, %.1f on walls 1-3, then %.2f per wall on walls 4-%d; %d controllers "
                "after %d walls (trial 1)",
                mean_new[0], walls > 1 ? mean_new[1] : 0.0, walls > 2 ? mean_new[2] : 0.0, after3, walls,
                first_cumulative.back(), walls);
  r.headline = h;
  // The wall after which a wall meets, on average, under half a new context.
  int flat = walls;
  for (int i = walls - 1; i >= 0 && mean_new[size_t(i)] < 0.5; --i) flat = i;
  char a[80], b[80];
  std::snprintf(a, sizeof a, "%d", flat);
  std::snprintf(b, sizeof b, "%d", first_cumulative.back());
  r.rows.push_back({"§4.2.6, Fig. 4-32", "walls after which no new contexts are met (mean < 0.5 per wall)", "about 3", a, trials, ""});
  r.rows.push_back({"§4.2.6, Fig. 4-32", "controllers built over the wall sequence (trial 1)",
                    "38 (f0 to f37)", std::string(b) + " after " + std::to_string(walls) + " walls", 1, ""});
  return r;
}

} // namespace lcnp::exp
