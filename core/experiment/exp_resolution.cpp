// The §3.4 sensor-resolution check (Fig. 3-13) over the library: each task's planned path checked
// for waypoints closer than the sensing ball's diameter and for cells nearer an obstacle than the
// sensing radius (core/exec/resolution_check.h), under each scene's own error model.
#include "core/cspace/cspace.h"
#include "core/exec/resolution_check.h"
#include "core/experiment/exp_common.h"
#include "core/scene/scene_io.h"
#include "core/session/params.h"
#include "core/session/profiles.h"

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
    auto it = grids.find(obj->id);
    if (it == grids.end())
      it = grids.emplace(obj->id, buildOccupancy(obj->polygon, obstaclePolygons(sc.obstacles), gridSpecOf(params, sc.workspace))).first;
    const OccupancyGrid& grid = it->second;
    const PlannedPath path = planPath(grid, t.start, t.goal);
    if (!path.found) continue;
    const ResolutionReport rep = sensorResolutionCheck(grid, path, errorModelOf(params));
    ++tasks;
    flagged += !rep.ok();
    gaps += std::max(0, rep.waypoints - 1);
    close += int(rep.close_waypoints.size());
    cells += rep.cells;
    below += rep.cells_below;
    nlohmann::json j = toJson(rep);
    j["task"] = name + "/" + t.id;
    j["label"] = t.label;
    per_task.push_back(j);
    p.categories.push_back(t.id);
    wp.x.push_back(double(p.categories.size() - 1)), cl.x.push_back(double(p.categories.size() - 1));
    wp.y.push_back(rep.waypoints > 1 ? double(rep.close_waypoints.size()) / (rep.waypoints - 1) : 0.0);
    cl.y.push_back(rep.cells ? double(rep.cells_below) / rep.cells : 0.0);
  }
  p.series = {wp, cl};
  p.width = 960;
  savePlot(o, p, "sensor_resolution", r.files);
  r.figures = {{"tasks", per_task}, {"checked", tasks}, {"flagged", flagged}, {"waypoint_gaps", gaps}, {"close_gaps", close},
               {"cells", cells}, {"cells_below", below}};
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
  return r;
}

} // namespace lcnp::exp
