// Forward chaining (§3.3.1) on library tasks, and the thesis's claim about it for pushing (§4.2.7):
// using the local controllers in the planner to generate successive states "does not buy us any
// additional power". The planner's path and the forward-chained one (ExpandAndCheck simulating the
// controllers, core/exec/forward_chain.h) are verified on the same seeds.
#include "core/cspace/cspace.h"
#include "core/exec/forward_chain.h"
#include "core/experiment/exp_common.h"
#include "core/scene/scene_io.h"
#include "core/session/params.h"
#include "core/session/profiles.h"
#include "core/session/session.h"

#include <cstdio>

namespace lcnp::exp {

ExperimentResult forwardChaining(const ExperimentOptions& o) {
  ExperimentResult r;
  std::vector<std::pair<std::string, std::string>> tasks = {{"gap", "square-through-gap"}};
  if (!o.quick) {
    tasks.push_back({"clutter", "c-square"});
    tasks.push_back({"wall-sequence", "wall-1"});
  }
  const int seeds = seedsOr(o, 8, 4);
  nlohmann::json per_task = nlohmann::json::array();
  int worse_or_equal = 0, pruned_found = 0, pruned_lost = 0;
  double sa = 0, sb = 0, pa = 0, pb = 0;
  Plot bars;
  bars.title = "Planner's path vs forward chaining with the simulator (sec. 3.3.1)";
  bars.y_label = "mean pushes (verification runs)";
  PlotSeries ba, bb;
  ba.name = "planner's path";
  bb.name = "forward-chained path";
  ba.style = bb.style = SeriesStyle::Bars;
  for (size_t t = 0; t < tasks.size(); ++t) {
    const auto& [scene_name, task_id] = tasks[t];
    const Scene sc = loadScene(resolveScenePath(scene_name));
    const Task task = *sc.findTask(task_id);
    const Object obj = *sc.findObject(task.object);
    Params p = profileParams(o.profile, &sc);
    if (o.quick) p.fromJson({{"grid_nx", 64}, {"grid_ny", 64}, {"grid_nt", 36}, {"sim_step", 0.001}});
    const PushEnvironment env = environmentOf(sc, obj);
    const PushParams pp = pushParamsOf(p, &obj);
    auto grid = std::make_shared<const OccupancyGrid>(buildOccupancy(obj.polygon, obstaclePolygons(sc.obstacles), gridSpecOf(p, sc.workspace)));
    auto make_library = [&] { return makeControllerLibrary(env, obj, p, uint64_t(p.integer("seed"))); };
    const nlohmann::json no_options = nlohmann::json::object();
    SeededWorldFactory world = [&](uint64_t sd) {
      return makeSimWorld(WorldContext{sc, obj, env, p, pp, task.start, sd, no_options});
    };
    EngineParams ep = engineParamsOf(p);
    ep.prebuild_contexts = false;
    const PlannedPath nominal = planPath(*grid, task.start, task.goal);
    auto lib = make_library();
    // The thesis's second way first (unreached neighbours left out); where that cuts the tube, its
    // first way (every neighbour added, ordered by difficulty; unreached ones cost 4·T).
    ForwardChainResult f = forwardChainPlan(*grid, *lib, world, nominal, task.start, task.goal, ep, {});
    nlohmann::json row = {{"task", scene_name + "/" + task_id}, {"forward_chain_pruned", toJson(f)},
                          {"nominal_cells", nominal.cells.size() - 1}};
    ++(f.path.found ? pruned_found : pruned_lost);
    if (!f.path.found) {
      ForwardChainOptions ordered;
      ordered.prune_inaccessible = false;
      f = forwardChainPlan(*grid, *lib, world, nominal, task.start, task.goal, ep, ordered);
    }
    row["forward_chain"] = toJson(f);
    if (f.path.found) {
      VerifyOptions vo;
      vo.seeds = seeds;
      VerifyInputs vin{grid, nullptr, make_library, world, task, ep};
      const VerifyReport a = verifyPath(vin, nominal, nullptr, vo), b = verifyPath(vin, f.path, nullptr, vo);
      row["planner"] = {{"success_rate", a.success_rate}, {"mean_pushes", a.mean_pushes}, {"trouble", a.trouble.size()}};
      row["forward"] = {{"success_rate", b.success_rate}, {"mean_pushes", b.mean_pushes}, {"trouble", b.trouble.size()}};
      worse_or_equal += b.success_rate <= a.success_rate + 1.0 / seeds && b.mean_pushes >= 0.9 * a.mean_pushes;
      sa += a.success_rate, sb += b.success_rate, pa += a.mean_pushes, pb += b.mean_pushes;
      bars.categories.push_back(task_id);
      ba.x.push_back(double(bars.categories.size() - 1)), ba.y.push_back(a.mean_pushes);
      bb.x.push_back(double(bars.categories.size() - 1)), bb.y.push_back(b.mean_pushes);
    }
    say(o, row.dump());
    per_task.push_back(row);
  }
  bars.series = {ba, bb};
  savePlot(o, bars, "forward_chaining", r.files);
  const double n = std::max<size_t>(1, bars.categories.size());
  r.figures = {{"tasks", per_task}, {"seeds", seeds}, {"no_gain_tasks", worse_or_equal}, {"pruned_found", pruned_found},
               {"pruned_lost", pruned_lost},
               {"planner_success", sa / n}, {"forward_success", sb / n}, {"planner_pushes", pa / n}, {"forward_pushes", pb / n}};
  char h[300];
  std::snprintf(h, sizeof h,
                "planner's path: success %.2f, %.1f pushes; forward-chained: success %.2f, %.1f pushes (%zu tasks, %d seeds; "
                "no gain on %d)",
                sa / n, pa / n, sb / n, pb / n, bars.categories.size(), seeds, worse_or_equal);
  r.headline = h;
  char ours[200];
  std::snprintf(ours, sizeof ours, "no gain on %d of %zu tasks (success %.2f vs %.2f, pushes %.1f vs %.1f)", worse_or_equal,
                bars.categories.size(), sb / n, sa / n, pb / n, pa / n);
  r.rows.push_back({"§3.3.1, §4.2.7", "forward chaining with the simulator vs the planner's path (pushing)",
                    "no additional power in the pushing domain", ours, seeds,
                    pruned_lost ? "pruning unreached neighbours cut the tube on " + std::to_string(pruned_lost) +
                                      " task(s); those searched again with every neighbour ordered by difficulty"
                                : ""});
  return r;
}

} // namespace lcnp::exp
