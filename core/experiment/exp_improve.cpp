// Experiment 5 (§4.2.7, Figs. 4-35, 4-36): verify the nominal path in simulation, label its trouble
// segments, replan around them and verify again (core/exec/improve.h through Session::improve).
// Reported per round: trouble segments, success rate and mean pushes of the verification runs,
// path length; plotted: the first and the final path over the scene with the trouble spots.
#include "core/experiment/exp_common.h"
#include "core/experiment/path_series.h"
#include "core/scene/scene_io.h"
#include "core/session/session.h"

#include <cstdio>

namespace lcnp::exp {

ExperimentResult pathImprovement(const ExperimentOptions& o) {
  ExperimentResult r;
  // clutter/c-l: the L between blocks, where replanning helps (Fig. 4-35); gap/tri-through-gap:
  // the triangle through the gap, where the trouble spots move instead of vanishing (Fig. 4-36).
  // detour/gap-or-round (on a 96×96×36 grid, where the gaps are tight): the short route through two
  // gaps gives way to a completely different, longer route over the walls (Fig. 4-36's case).
  std::vector<std::pair<std::string, std::string>> tasks = {{"clutter", "c-l"}};
  if (!o.quick) {
    tasks.push_back({"gap", "tri-through-gap"});
    tasks.push_back({"detour", "gap-or-round"});
  }
  ImproveOptions io;
  io.rounds = o.quick ? 1 : 3;
  io.seeds = seedsOr(o, 8, 4);
  io.mode = ImproveMode::AvoidTrouble;  // way 1: trouble cells turn gray
  nlohmann::json per_task = nlohmann::json::array();
  int improved = 0;
  for (const auto& [scene_name, task] : tasks) {
    Session s;
    s.loadScene(scene_name);
    s.selectTask(task);
    s.setProfile(o.profile);
    if (scene_name == "detour") s.setParams({{"grid_nx", 96}, {"grid_ny", 96}, {"grid_nt", 36}});
    ImproveReport rep = s.improve(io, [&](const ImproveRound& x) {
      char line[200];
      std::snprintf(line, sizeof line, "%s round %d: %zu trouble segments, success %.2f, %.1f pushes", task.c_str(),
                    x.round, x.trouble_segments.size(), x.success_rate, x.mean_pushes);
      say(o, line);
    });
    nlohmann::json rounds = nlohmann::json::array();
    for (const ImproveRound& x : rep.rounds)
      rounds.push_back({{"round", x.round}, {"trouble_segments", x.trouble_segments.size()},
                        {"success_rate", x.success_rate}, {"mean_pushes", x.mean_pushes},
                        {"path_length", x.path_length}, {"path_cells", x.path_cells}, {"gray_cells", x.gray_cells},
                        {"passable_cells", x.passable_cells}, {"used_gray", x.used_gray}});
    const ImproveRound* first = rep.rounds.empty() ? nullptr : &rep.rounds.front();
    const ImproveRound* last = rep.rounds.empty() ? nullptr : &rep.rounds[size_t(rep.final_round)];
    const bool better = first && last && rep.final_round > 0 &&
                        (last->success_rate > first->success_rate ||
                         (last->success_rate == first->success_rate && last->mean_pushes < first->mean_pushes));
    improved += better;
    per_task.push_back({{"scene", scene_name}, {"task", task}, {"rounds", rounds}, {"final_round", rep.final_round},
                        {"converged", rep.converged}, {"stop_reason", rep.stop_reason}, {"improved", better}});
    if (!first) continue;
    // Fig. 4-35: the scene, the first path with its trouble segments, the final path.
    Plot p;
    p.title = "Replanning around trouble spots: " + task + " (Fig. 4-35)";
    p.x_label = "x (m)";
    p.y_label = "y (m)";
    p.equal_aspect = true;
    auto snap = s.snapshot();
    p.series = sceneSeries(*snap->scene);
    p.series.push_back(outlineAt(snap->object, snap->task.start, "start", {255, 127, 14}));
    p.series.push_back(outlineAt(snap->object, snap->task.goal, "goal", {44, 160, 44}));
    p.series.push_back(pathSeries(first->path, "round 0 path", {31, 119, 180}));
    PlotSeries trouble;
    trouble.name = "trouble segments (round 0)";
    trouble.style = SeriesStyle::Markers;
    trouble.rgb = Rgb3{214, 39, 40};
    for (int i : first->trouble_segments) {
      const SegmentVerdict& v = first->segments[size_t(i)];
      trouble.x.insert(trouble.x.end(), {v.from.x, 0.5 * (v.from.x + v.to.x), v.to.x});
      trouble.y.insert(trouble.y.end(), {v.from.y, 0.5 * (v.from.y + v.to.y), v.to.y});
    }
    p.series.push_back(trouble);
    const ImproveRound& tried = rep.rounds.back();
    if (tried.round != rep.final_round && tried.round > 0)  // the last replan, kept or not
      p.series.push_back(pathSeries(tried.path, "round " + std::to_string(tried.round) + " path (not kept)", {148, 103, 189}));
    if (rep.final_round > 0) p.series.push_back(pathSeries(last->path, "final path (round " + std::to_string(rep.final_round) + ")", {44, 160, 44}));
    savePlot(o, p, "improve_" + task, r.files);
    // Fig. 4-36: the rounds — trouble spots may move rather than vanish.
    Plot q;
    q.title = "Verification rounds: " + task + " (Fig. 4-36)";
    q.x_label = "round";
    q.y_label = "count / rate";
    PlotSeries ts, sr;
    ts.name = "trouble segments";
    sr.name = "success rate x 10";
    ts.style = sr.style = SeriesStyle::Bars;
    for (const ImproveRound& x : rep.rounds) {
      q.categories.push_back(std::to_string(x.round));
      ts.x.push_back(x.round), ts.y.push_back(double(x.trouble_segments.size()));
      sr.x.push_back(x.round), sr.y.push_back(10 * x.success_rate);
    }
    q.series = {ts, sr};
    savePlot(o, q, "improve_rounds_" + task, r.files);
  }
  r.figures = {{"tasks", per_task}, {"improved_tasks", improved}, {"seeds_per_round", io.seeds}, {"rounds", io.rounds},
               {"mode", improveModeName(io.mode)}};
  std::string h;
  for (const auto& t : per_task) {
    const auto& rs = t["rounds"];
    const auto& f = rs[t["final_round"].get<size_t>()];
    char b[300];
    std::snprintf(b, sizeof b, "%s%s: round 0 %d trouble segments, success %.2f, %.1f pushes -> final round %d %d trouble, %.2f, %.1f pushes (%s)",
                  h.empty() ? "" : "; ", (t["scene"].get<std::string>() + "/" + t["task"].get<std::string>()).c_str(), rs[0]["trouble_segments"].get<int>(),
                  rs[0]["success_rate"].get<double>(), rs[0]["mean_pushes"].get<double>(), t["final_round"].get<int>(),
                  f["trouble_segments"].get<int>(), f["success_rate"].get<double>(), f["mean_pushes"].get<double>(),
                  t["stop_reason"].get<std::string>().c_str());
    h += b;
    char ours[160];
    std::snprintf(ours, sizeof ours, "trouble segments %d -> %d, success %.2f -> %.2f (%s)", rs[0]["trouble_segments"].get<int>(),
                  f["trouble_segments"].get<int>(), rs[0]["success_rate"].get<double>(), f["success_rate"].get<double>(),
                  t["stop_reason"].get<std::string>().c_str());
    r.rows.push_back({"§4.2.7, Figs. 4-35, 4-36", "path improvement on " + t["scene"].get<std::string>() + "/" + t["task"].get<std::string>(),
                      "the path changes near the trouble spot; not always convergent in tight places", ours, io.seeds, ""});
  }
  r.headline = h;
  return r;
}

} // namespace lcnp::exp
