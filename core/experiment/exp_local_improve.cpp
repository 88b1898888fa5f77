// §4.2.7 ways 3 and 4 (core/plan/deform.h, core/plan/multigrid.h, core/exec/improve_local.cpp): the
// trouble segments of library tasks before and after deforming the path about them and after a finer
// grid about them, each verified in simulation; and a task the coarse grid has no path for, planned on
// the grid refined where the coarse resolution lost free space.
#include "core/experiment/exp_common.h"
#include "core/experiment/path_series.h"
#include "core/session/session.h"

#include <cstdio>

namespace lcnp::exp {

namespace {

struct LocalTask {
  std::string scene, task;
  int nx = 0, ny = 0, nt = 0;  // 0: the scene's own grid
};

void setGrid(Session& s, const LocalTask& t) {
  if (t.nx > 0) s.setParams({{"grid_nx", t.nx}, {"grid_ny", t.ny}, {"grid_nt", t.nt}});
}

struct WayTotals {
  int tasks = 0, trouble_before = 0, trouble_after = 0, changed = 0, segments_before = 0, segments_after = 0;
  double success_before = 0, success_after = 0, pushes_before = 0, pushes_after = 0;
};

} // namespace

ExperimentResult localPathImprovement(const ExperimentOptions& o) {
  ExperimentResult r;
  // Tasks whose round-0 path has trouble segments (docs/path-improvement.md): the triangle through the
  // gap, and the two gaps of the detour scene on the 96 × 96 × 36 grid where they are tight.
  std::vector<LocalTask> tasks = {{"gap", "tri-through-gap"}};
  if (!o.quick) tasks.push_back({"detour", "gap-or-round", 96, 96, 36});
  // The coarse grid with no path: on 20 × 20 × 36 (2.3 cm cells) no free cell leads the triangle
  // through the 3 in gap (`lcnp plan gap --task tri-through-gap --grid 20x20x36`: no path).
  const LocalTask blocked{"gap", "tri-through-gap", 20, 20, 36};
  ImproveOptions io;
  io.rounds = o.quick ? 1 : 2;
  io.seeds = seedsOr(o, 6, 3);
  nlohmann::json per = nlohmann::json::array();
  Plot bars;
  bars.title = "Trouble segments before and after ways 3 and 4 (sec. 4.2.7)";
  bars.y_label = "trouble segments";
  PlotSeries b0, bd, bm;
  b0.name = "round 0 (planner's path)";
  bd.name = "after deformation (way 3)";
  bm.name = "after multigrid (way 4)";
  b0.style = bd.style = bm.style = SeriesStyle::Bars;
  WayTotals tot[2];
  for (const LocalTask& t : tasks) {
    const std::string id = t.scene + "/" + t.task;
    bars.categories.push_back(t.task);
    const double x = double(bars.categories.size() - 1);
    Plot paths;
    paths.title = "Ways 3 and 4 on " + id + " (sec. 4.2.7)";
    paths.x_label = "x (m)";
    paths.y_label = "y (m)";
    paths.equal_aspect = true;
    for (int w = 0; w < 2; ++w) {
      Session s;
      s.loadScene(t.scene);
      s.selectTask(t.task);
      s.setProfile(o.profile);
      setGrid(s, t);
      ImproveOptions wo = io;
      wo.way = w == 0 ? ImproveWay::Deform : ImproveWay::Multigrid;
      const ImproveReport rep = s.improve(wo, [&](const ImproveRound& x) {
        char line[200];
        std::snprintf(line, sizeof line, "%s %s round %d: %zu trouble segments, success %.2f, %.1f pushes", id.c_str(),
                      improveWayName(wo.way), x.round, x.trouble_segments.size(), x.success_rate, x.mean_pushes);
        say(o, line);
      });
      if (rep.rounds.empty()) continue;
      const ImproveRound& first = rep.rounds.front();
      const ImproveRound& last = rep.rounds.back();  // the way's own answer: the last path it made
      const ImproveRound& fin = rep.rounds[size_t(rep.final_round)];
      WayTotals& T = tot[w];
      ++T.tasks;
      T.trouble_before += int(first.trouble_segments.size());
      T.trouble_after += int(last.trouble_segments.size());
      T.segments_before += int(first.segments.size());
      T.segments_after += int(last.segments.size());
      T.changed += rep.rounds.size() > 1;
      T.success_before += first.success_rate;
      T.success_after += last.success_rate;
      T.pushes_before += first.mean_pushes;
      T.pushes_after += last.mean_pushes;
      if (w == 0) b0.x.push_back(x), b0.y.push_back(double(first.trouble_segments.size()));
      (w == 0 ? bd : bm).x.push_back(x);
      (w == 0 ? bd : bm).y.push_back(double(last.trouble_segments.size()));
      nlohmann::json rounds = nlohmann::json::array();
      for (const ImproveRound& q : rep.rounds) rounds.push_back(toJson(q, false));
      per.push_back({{"task", id}, {"way", improveWayName(wo.way)}, {"rounds", rounds}, {"final_round", rep.final_round},
                     {"final_trouble", fin.trouble_segments.size()}, {"stop_reason", rep.stop_reason}});
      if (w == 0) {
        auto snap = s.snapshot();
        paths.series = sceneSeries(*snap->scene);
        paths.series.push_back(pathSeries(first.path, "round 0 path", {31, 119, 180}));
      }
      if (rep.rounds.size() > 1)
        paths.series.push_back(pathSeries(last.path, std::string(w == 0 ? "deformed" : "multigrid") + " path (round " +
                                                              std::to_string(last.round) + ")",
                                               w == 0 ? Rgb3{214, 39, 40} : Rgb3{44, 160, 44}));
    }
    savePlot(o, paths, "local_improve_" + t.task, r.files);
  }
  bars.series = {b0, bd, bm};
  savePlot(o, bars, "local_improve_trouble", r.files);

  // Way 4 where the coarse grid has no path at all.
  nlohmann::json blocked_json;
  std::string blocked_ours = "not run (quick)";
  if (!o.quick) {
    Session s;
    s.loadScene(blocked.scene);
    s.selectTask(blocked.task);
    s.setProfile(o.profile);
    setGrid(s, blocked);
    s.buildCSpace();
    const PlannedPath coarse = s.plan();
    ImproveOptions wo = io;
    wo.way = ImproveWay::Multigrid;
    wo.rounds = 0;
    const ImproveReport rep = s.improve(wo);
    const bool fine = !rep.rounds.empty();
    const double succ = fine ? rep.rounds[0].success_rate : 0;
    blocked_json = {{"task", blocked.scene + "/" + blocked.task},
                    {"grid", {blocked.nx, blocked.ny, blocked.nt}},
                    {"coarse_path", coarse.found},
                    {"fine_path", fine},
                    {"stop_reason", rep.stop_reason}};
    if (fine) blocked_json["round"] = toJson(rep.rounds[0], false);
    char b[200];
    std::snprintf(b, sizeof b, "coarse %dx%dx%d: %s; refined x2: %s, success %.2f", blocked.nx, blocked.ny, blocked.nt,
                  coarse.found ? "path" : "no path", fine ? "path" : "no path", succ);
    blocked_ours = b;
  }
  const char* names[2] = {"deform", "multigrid"};
  nlohmann::json ways = nlohmann::json::object();
  std::string head;
  for (int w = 0; w < 2; ++w) {
    const WayTotals& T = tot[w];
    const double n = std::max(1, T.tasks);
    ways[names[w]] = {{"tasks", T.tasks},
                      {"trouble_before", T.trouble_before},
                      {"trouble_after", T.trouble_after},
                      {"segments_before", T.segments_before},
                      {"segments_after", T.segments_after},
                      {"tasks_changed", T.changed},
                      {"success_before", T.success_before / n},
                      {"success_after", T.success_after / n},
                      {"pushes_before", T.pushes_before / n},
                      {"pushes_after", T.pushes_after / n}};
    char ours[220];
    std::snprintf(ours, sizeof ours,
                  "%s: %d of %d -> %d of %d segments in trouble over %d tasks; success %.2f -> %.2f, %.1f -> %.1f pushes",
                  w == 0 ? "deformed" : "refined", T.trouble_before, T.segments_before, T.trouble_after, T.segments_after,
                  T.tasks, T.success_before / n, T.success_after / n, T.pushes_before / n, T.pushes_after / n);
    head += std::string(head.empty() ? "" : "; ") + names[w] + ": " + ours;
    r.rows.push_back({"§4.2.7, way " + std::to_string(w + 3),
                      w == 0 ? "trouble segments before -> after deforming the path locally about them"
                             : "trouble segments before -> after a finer grid (x-y doubled) about them",
                      w == 0 ? "proposed, not implemented (\"harder to do unless one uses path homotopy methods\"); no number"
                             : "proposed, not implemented (\"multi-grid approaches are common\"); no number",
                      ours, io.seeds, ""});
  }
  r.rows.push_back({"§4.2.7, way 4", "a task with no path on the coarse grid, planned on the grid refined where it lost free space",
                    "proposed (\"increase the sampling size\"); no number", blocked_ours, o.quick ? 0 : io.seeds, ""});
  r.figures = {{"tasks", per}, {"ways", ways}, {"no_coarse_path", blocked_json}, {"seeds_per_round", io.seeds},
               {"rounds", io.rounds}};
  r.headline = head + "; no coarse path: " + blocked_ours;
  return r;
}

} // namespace lcnp::exp
