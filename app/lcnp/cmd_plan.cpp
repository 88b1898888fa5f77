// lcnp plan: build the C-space of a scene's task object and plan the nominal path (§4.2.4).
#include "app/lcnp/cli.h"
#include "app/lcnp/cli_session.h"
#include "core/session/session.h"
#include "core/util/error.h"

#include <cctype>
#include <cstdio>
#include <iostream>

using namespace lcnp;
using nlohmann::json;

namespace {


int run(const cli::Args& a) {
  Session s;
  s.loadScene(cli::sceneArgument(a));
  if (auto t = a.opt("--task")) s.selectTask(*t);
  if (auto k = a.opt("--search")) {
    if (*k != "bfs" && *k != "best") throw InputError("", "", "--search expects bfs or best, got '" + *k + "'");
    cli::setParamFromFlag(s, "--search", "search", *k);
  }
  if (auto g = a.opt("--grid")) {
    auto v = cli::parseGridFlag(*g);
    cli::setParamFromFlag(s, "--grid", "grid_nx", v[0]);
    cli::setParamFromFlag(s, "--grid", "grid_ny", v[1]);
    cli::setParamFromFlag(s, "--grid", "grid_nt", v[2]);
  }
  if (a.has("--intermediate-points")) cli::setParamFromFlag(s, "--intermediate-points", "intermediate_points", true);
  s.buildCSpace();
  PlannedPath p = s.plan();
  auto snap = s.snapshot();
  json w = json::array();
  for (const Pose2& q : p.waypoints) w.push_back({q.x, q.y, radToDeg(q.theta)});
  json out = {{"scene", snap->scene ? snap->scene->name : ""},
              {"task", snap->task_id},
              {"search", snap->params["search"]},
              {"grid", {snap->grid.nx, snap->grid.ny, snap->grid.nt}},
              {"found", p.found},
              {"reason", p.found ? json() : json(p.reason)},
              {"cells", p.cells.size()},
              {"segments", p.segments.size()},
              {"expanded", p.expanded},
              {"start_snapped", p.start_snapped},
              {"goal_snapped", p.goal_snapped},
              {"plan_ms", p.ms},
              {"cspace_ms", snap->cspace_ms},
              {"waypoints", w}};
  if (a.json()) {
    cli::printJson(out);
  } else {
    std::printf("%s / %s: grid %dx%dx%d, C-space %.1f ms\n", out["scene"].get<std::string>().c_str(),
                snap->task_id.c_str(), snap->grid.nx, snap->grid.ny, snap->grid.nt, snap->cspace_ms);
    if (!p.found) {
      std::printf("no path: %s\n", p.reason.c_str());
    } else {
      std::printf("path: %zu cells, %zu segments, %zu expanded, %.2f ms (%s)\n", p.cells.size(), p.segments.size(),
                  p.expanded, p.ms, snap->params["search"].get<std::string>().c_str());
      for (size_t i = 0; i < p.waypoints.size(); ++i)
        std::printf("  x%-3zu %8.4f %8.4f %7.1f deg\n", i, p.waypoints[i].x, p.waypoints[i].y, radToDeg(p.waypoints[i].theta));
    }
  }
  return 0;  // "no path" is an answer, not bad input
}

cli::Register reg({"plan", "plan the nominal path of a scene's task on the C-space grid",
                   "usage: lcnp plan SCENE [--task ID] [--search bfs|best] [--grid NXxNYxNT] [--intermediate-points] [--json]\n\n"
                   "Builds the 2+1D C-space of the task's object and searches it (6 neighbours, θ wraps).\n"
                   "SCENE is a scene file or a library name (see lcnp tasks). --task defaults to the scene's\n"
                   "first task. Prints found, cells, segments, plan_ms, cspace_ms and the waypoints\n"
                   "[x, y, theta_deg] (metres, degrees). --intermediate-points post-processes the path with §3.4's\n"
                   "intermediate points (long segments split, an approach point before each turn, no two\n"
                   "waypoints closer than the sensing ball's diameter), as `lcnp run --intermediate-points` does.",
                   {{"--task", 1}, {"--search", 1}, {"--grid", 1}, {"--intermediate-points", 0}, {"--json", 0}},
                   run});

} // namespace
