// lcnp tasks: list a scene's tasks (object, start and goal poses, tolerances) and check their poses.
#include "app/lcnp/cli.h"
#include "core/scene/scene_io.h"
#include "core/util/error.h"

#include <cstdio>
#include <iostream>

using namespace lcnp;
using nlohmann::json;

namespace {

json poseJson(const Pose2& p) { return {{"x", p.x}, {"y", p.y}, {"theta_deg", radToDeg(p.theta)}}; }
json idList(const std::vector<std::string>& v) { return json(v); }

int run(const cli::Args& a) {
  const std::string path = resolveScenePath(cli::sceneArgument(a));
  Scene s = loadScene(path);
  for (const std::string& w : s.warnings) std::cerr << "warning: " << w << "\n";

  json tasks = json::array();
  for (const Task& t : s.tasks) {
    const Object* o = s.findObject(t.object);  // the loader guarantees it exists
    tasks.push_back({{"id", t.id},
                     {"object", t.object},
                     {"shape", o->shape},
                     {"start", poseJson(t.start)},
                     {"goal", poseJson(t.goal)},
                     {"tolerance", {{"position", t.tolerance.position}, {"theta_deg", radToDeg(t.tolerance.theta)}}},
                     {"start_hits", idList(collidingObstacles(s, o->polygon, t.start))},
                     {"goal_hits", idList(collidingObstacles(s, o->polygon, t.goal))}});
  }
  if (a.json()) {
    cli::printJson({{"scene", s.name}, {"file", path}, {"tasks", tasks}});
    return 0;
  }
  std::printf("%s (%s): %zu task%s\n", s.name.c_str(), path.c_str(), s.tasks.size(), s.tasks.size() == 1 ? "" : "s");
  if (s.tasks.empty()) return 0;
  std::printf("%-20s %-10s %-24s %-24s %-14s %s\n", "task", "object", "start x, y m, theta deg", "goal x, y m, theta deg",
              "tol m, deg", "poses");
  for (const json& t : tasks) {
    auto pose = [](const json& p) {
      char b[64];
      std::snprintf(b, sizeof b, "%.4f %.4f %7.2f", p["x"].get<double>(), p["y"].get<double>(), p["theta_deg"].get<double>());
      return std::string(b);
    };
    char tol[48];
    std::snprintf(tol, sizeof tol, "%.4f %.1f", t["tolerance"]["position"].get<double>(),
                  t["tolerance"]["theta_deg"].get<double>());
    std::string hits = "free";
    for (const char* k : {"start_hits", "goal_hits"})
      for (const json& h : t[k]) hits = (hits == "free" ? std::string() : hits + ", ") + (k[0] == 's' ? "start hits " : "goal hits ") + h.get<std::string>();
    std::printf("%-20s %-10s %-24s %-24s %-14s %s\n", t["id"].get<std::string>().c_str(),
                t["object"].get<std::string>().c_str(), pose(t["start"]).c_str(), pose(t["goal"]).c_str(), tol,
                hits.c_str());
  }
  return 0;
}

cli::Register reg({"tasks", "list a scene's tasks (object, start, goal, tolerance)",
                   "usage: lcnp tasks SCENE [--json]\n\n"
                   "Lists the tasks of a scene file or library environment (e.g. peg-in-hole): id, object, start and\n"
                   "goal poses (metres, degrees), tolerance, and the obstacles the object would overlap at its start\n"
                   "or goal (none for a well-posed task).",
                   {{"--json", 0}},
                   run});

} // namespace
