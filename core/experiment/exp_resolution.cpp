// The §3.4 sensor-resolution check (Fig. 3-13) over the library: each task's planned path checked
// for waypoints closer than the sensing ball's diameter and for cells nearer an obstacle than the
// sensing radius (core/exec/resolution_check.h), under each scene's own error model.
#include "core/cspace/cspace.h"
#include "core/exec/resolution_check.h"
#include "core/experiment/exp_common.h"
#include "core/plan/intermediate.h"
#include "core/scene/scene_io.h"
#include "core/session/params.h"
#include "core/session/profiles.h"
#include "core/session/session.h"

#include <cstdio>
#include <map>

namespace lcnp::exp {

ExperimentResult sensorResolution(const ExperimentOptions& o) {
  ExperimentResult r;
  // A deterministic sample of the library (the first 3 tasks of each label in each scene), on the
  // profile's grid and error models (a profile that fixes the error models wins over the scene's).
  const std::vector<std::pair<std::string, std::string>> sample = o.quick ? librarySample(2, {"gap"}) : librarySample(3);
  nlohmann::json per_task = nlohmann::json::array();
  int tasks = 0, flagged = 0, gaps = 0, close = 0, cells = 0, below = 0;
  int long_before = 0, long_after = 0, close_after = 0, gaps_after = 0;
  Plot p;
  p.title = "Path features below the sensor resolution (sec. 3.4, Fig. 3-13)";
  p.y_label = "fraction";
  PlotSeries wp, cl;
  wp.name = "waypoint gaps below 2 x position error";
  cl.name = "cells nearer an obstacle than the position error";
  wp.style = cl.style = SeriesStyle::Bars;
  std::string loaded;
  Scene sc;
  std::map<std::string, OccupancyGrid> grids;  // one C-space per scene and object
  for (const auto& [name, task_id] : sample) {
    if (name != loaded) sc = loadScene(resolveScenePath(name)), loaded = name, grids.clear();
    const Task& t = *sc.findTask(task_id);
    const Object* obj = sc.findObject(t.object);
    if (!obj) continue;
    const Params params = profileParams(o.profile, &sc);
    const ErrorModel errors = errorModelOf(params);
    auto it = grids.find(obj->id);
    if (it == grids.end())
      it = grids.emplace(obj->id, buildOccupancy(obj->polygon, obstaclePolygons(sc.obstacles), gridSpecOf(params, sc.workspace))).first;
    const OccupancyGrid& grid = it->second;
    const PlannedPath path = planPath(grid, t.start, t.goal);
    if (!path.found) continue;
    const ResolutionReport rep = sensorResolutionCheck(grid, path, errors);
    // The remedy (§3.4, Fig. 3-12): intermediate points, as `lcnp plan --intermediate-points` adds them.
    IntermediateOptions io;
    io.min_spacing = 2 * errors.position;
    io.d_max = maxRadius(obj->polygon);
    const PlannedPath with = withIntermediatePoints(grid.spec, path, io);
    const SpacingCount sb = waypointSpacing(grid.spec, path, io), sa = waypointSpacing(grid.spec, with, io);
    const ResolutionReport after = sensorResolutionCheck(grid, with, errors);
    long_before += sb.long_gaps;
    long_after += sa.long_gaps;
    close_after += int(after.close_waypoints.size());
    gaps_after += std::max(0, after.waypoints - 1);
    ++tasks;
    flagged += !rep.ok();
    gaps += std::max(0, rep.waypoints - 1);
    close += int(rep.close_waypoints.size());
    cells += rep.cells;
    below += rep.cells_below;
    nlohmann::json j = toJson(rep);
    j["task"] = name + "/" + t.id;
    j["label"] = t.label;
    j["intermediate"] = {{"waypoints", after.waypoints}, {"close_waypoints", after.close_waypoints},
                         {"long_gaps_before", sb.long_gaps}, {"long_gaps_after", sa.long_gaps}};
    per_task.push_back(j);
    p.categories.push_back(t.id);
    wp.x.push_back(double(p.categories.size() - 1)), cl.x.push_back(double(p.categories.size() - 1));
    wp.y.push_back(rep.waypoints > 1 ? double(rep.close_waypoints.size()) / (rep.waypoints - 1) : 0.0);
    cl.y.push_back(rep.cells ? double(rep.cells_below) / rep.cells : 0.0);
  }
  // Run success with and without the remedy, under the experiment's profile, on the tasks through
  // gaps and along walls (where Figs. 3-12 and 3-13 place the trouble).
  std::vector<std::pair<std::string, std::string>> run_tasks = {{"gap", "bar-through-gap"}};
  if (!o.quick) {
    run_tasks.push_back({"gap", "tri-through-gap"});
    run_tasks.push_back({"wall-sequence", "wall-2"});
    run_tasks.push_back({"clutter", "c-l"});
  }
  const int run_seeds = seedsOr(o, 6, 2);
  int runs = 0, ok_without = 0, ok_with = 0;
  double pushes_without = 0, pushes_with = 0;
  nlohmann::json run_json = nlohmann::json::array();
  for (const auto& [scene_name, task] : run_tasks) {
    int ok[2] = {0, 0};
    double pushes[2] = {0, 0};
    for (int with = 0; with < 2; ++with) {
      Session s;
      s.loadScene(scene_name);
      s.selectTask(task);
      s.setProfile(o.profile);
      s.setParam("intermediate_points", with == 1);
      for (int k = 0; k < run_seeds; ++k) {
        s.setParam("seed", 1 + k);
        s.reset();
        const RunMetrics m = s.run();
        ok[with] += m.success;
        pushes[with] += m.steps;
      }
    }
    runs += run_seeds;
    ok_without += ok[0];
    ok_with += ok[1];
    pushes_without += pushes[0];
    pushes_with += pushes[1];
    run_json.push_back({{"task", scene_name + "/" + task}, {"seeds", run_seeds}, {"successes_without", ok[0]},
                        {"successes_with", ok[1]}, {"mean_pushes_without", pushes[0] / run_seeds},
                        {"mean_pushes_with", pushes[1] / run_seeds}});
    say(o, scene_name + "/" + task + ": " + std::to_string(ok[0]) + " -> " + std::to_string(ok[1]) + " of " +
               std::to_string(run_seeds) + " with intermediate points");
  }
  p.series = {wp, cl};
  p.width = 960;
  savePlot(o, p, "sensor_resolution", r.files);
  r.figures = {{"tasks", per_task}, {"checked", tasks}, {"flagged", flagged}, {"waypoint_gaps", gaps}, {"close_gaps", close},
               {"cells", cells}, {"cells_below", below},
               {"intermediate", {{"long_gaps_before", long_before}, {"long_gaps_after", long_after},
                                 {"waypoint_gaps_after", gaps_after}, {"close_gaps_after", close_after},
                                 {"runs", run_json}, {"runs_per_setting", runs}, {"successes_without", ok_without},
                                 {"successes_with", ok_with}, {"mean_pushes_without", runs ? pushes_without / runs : 0.0},
                                 {"mean_pushes_with", runs ? pushes_with / runs : 0.0}}}};
  char h[300];
  std::snprintf(h, sizeof h,
                "%d of %d planned paths have features below the sensor resolution: %d of %d waypoint gaps under the "
                "sensing ball's diameter, %d of %d cells nearer an obstacle than its radius",
                flagged, tasks, close, gaps, below, cells);
  r.headline = h;
  char ours[200];
  std::snprintf(ours, sizeof ours, "%d of %d paths; %d of %d waypoint gaps, %d of %d cells", flagged, tasks, close, gaps, below, cells);
  r.rows.push_back({"§3.4, Fig. 3-13", "planned paths with turns, intermediate points or geometry below the sensor resolution",
                    "can be checked with geometric computations (no number)", ours, 0,
                    std::to_string(sample.size()) + " library tasks (the first 3 of each label in each scene), the profile's error models"});
  char rem[260];
  std::snprintf(rem, sizeof rem,
                "gaps over 4 x the sensing diameter %d -> %d, gaps under it %d of %d -> %d of %d; success %d -> %d of %d "
                "runs, %.1f -> %.1f pushes",
                long_before, long_after, close, gaps, close_after, gaps_after, ok_without, ok_with, runs,
                runs ? pushes_without / runs : 0.0, runs ? pushes_with / runs : 0.0);
  r.rows.push_back({"§3.4, Fig. 3-12", "intermediate points on the nominal path: waypoint gaps and run success without -> with",
                    "\"if we introduce an intermediate point like R, this problem disappears\" (no number)", rem, run_seeds,
                    ""});
  return r;
}

} // namespace lcnp::exp
