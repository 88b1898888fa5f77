// lcnp tasks: list a scene's tasks (object, label, start and goal poses, tolerances) and check their
// poses; --check also checks every task on the scene's C-space grid (free and connected).
#include "app/lcnp/cli.h"
#include "core/cspace/task_check.h"
#include "core/scene/scene_io.h"
#include "core/util/error.h"

#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>

using namespace lcnp;
using nlohmann::json;

namespace {

json poseJson(const Pose2& p) { return {{"x", p.x}, {"y", p.y}, {"theta_deg", radToDeg(p.theta)}}; }
json idList(const std::vector<std::string>& v) { return json(v); }

std::string poseText(const json& p) {
  char b[64];
  std::snprintf(b, sizeof b, "%.4f %.4f %7.2f", p["x"].get<double>(), p["y"].get<double>(), p["theta_deg"].get<double>());
  return b;
}

// One scene's task list (and checks); counts what failed the check into `failed`.
json sceneTasks(const std::string& path, bool check, int& failed) {
  Scene s = loadScene(path);
  for (const std::string& w : s.warnings) std::cerr << "warning: " << w << "\n";
  std::vector<TaskCheck> checks;
  if (check) checks = checkSceneTasks(s);
  json tasks = json::array();
  for (size_t i = 0; i < s.tasks.size(); ++i) {
    const Task& t = s.tasks[i];
    const Object* o = s.findObject(t.object);  // the loader guarantees it exists
    json j = {{"id", t.id},
              {"object", t.object},
              {"shape", o->shape},
              {"label", t.label},
              {"start", poseJson(t.start)},
              {"goal", poseJson(t.goal)},
              {"tolerance", {{"position", t.tolerance.position}, {"theta_deg", radToDeg(t.tolerance.theta)}}},
              {"start_hits", idList(collidingObstacles(s, o->polygon, t.start))},
              {"goal_hits", idList(collidingObstacles(s, o->polygon, t.goal))}};
    if (check) {
      const TaskCheck& c = checks[i];
      j["check"] = {{"ok", c.ok()},          {"verdict", c.verdict()},        {"start_cell_free", c.start_cell_free},
                    {"goal_cell_free", c.goal_cell_free}, {"connected", c.connected}, {"ms", c.check_ms}};
      failed += !c.ok();
    }
    tasks.push_back(j);
  }
  return {{"scene", s.name}, {"file", path}, {"tasks", tasks}};
}

void printScene(const json& sc, bool check) {
  const size_t n = sc["tasks"].size();
  std::printf("%s (%s): %zu task%s\n", sc["scene"].get<std::string>().c_str(), sc["file"].get<std::string>().c_str(), n,
              n == 1 ? "" : "s");
  if (n == 0) return;
  std::printf("%-26s %-20s %-12s %-24s %-24s %-14s %s\n", "task", "object", "label", "start x, y m, theta deg",
              "goal x, y m, theta deg", "tol m, deg", check ? "check" : "poses");
  for (const json& t : sc["tasks"]) {
    char tol[48];
    std::snprintf(tol, sizeof tol, "%.4f %.1f", t["tolerance"]["position"].get<double>(),
                  t["tolerance"]["theta_deg"].get<double>());
    std::string last;
    if (check) {
      last = t["check"]["verdict"].get<std::string>();
    } else {
      last = "free";
      for (const char* k : {"start_hits", "goal_hits"})
        for (const json& h : t[k])
          last = (last == "free" ? std::string() : last + ", ") + (k[0] == 's' ? "start hits " : "goal hits ") + h.get<std::string>();
    }
    const std::string label = t["label"].get<std::string>();
    std::printf("%-26s %-20s %-12s %-24s %-24s %-14s %s\n", t["id"].get<std::string>().c_str(),
                t["object"].get<std::string>().c_str(), label.empty() ? "-" : label.c_str(), poseText(t["start"]).c_str(),
                poseText(t["goal"]).c_str(), tol, last.c_str());
  }
}

int run(const cli::Args& a) {
  const bool check = a.has("--check"), all = a.has("--all");
  std::vector<std::string> paths;
  if (all) {
    if (!a.positional.empty()) throw InputError("", "", "--all takes no SCENE (it lists every library environment)");
    for (const std::string& e : listEnvironments()) paths.push_back(resolveScenePath(e));
  } else {
    paths.push_back(resolveScenePath(cli::sceneArgument(a)));
  }
  const auto t0 = std::chrono::steady_clock::now();
  int failed = 0;
  json scenes = json::array();
  for (const std::string& p : paths) scenes.push_back(sceneTasks(p, check, failed));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // Tasks per label (and per shape when several scenes are listed).
  std::map<std::string, int> per_label;
  size_t total = 0;
  for (const json& sc : scenes)
    for (const json& t : sc["tasks"]) ++per_label[t["label"].get<std::string>().empty() ? "(none)" : t["label"].get<std::string>()], ++total;
  if (a.json()) {
    json out = all ? json{{"scenes", scenes}} : scenes[0];
    out["per_label"] = per_label;
    if (check) out["check"] = {{"tasks", total}, {"failed", failed}, {"seconds", seconds}};
    cli::printJson(out);
  } else {
    for (const json& sc : scenes) printScene(sc, check);
    std::string labels;
    for (const auto& [l, n] : per_label) labels += (labels.empty() ? "" : ", ") + l + " " + std::to_string(n);
    std::printf("%zu tasks by label: %s\n", total, labels.c_str());
    if (check)
      std::printf("check: %zu tasks, %d not free and connected, %.1f s\n", total, failed, seconds);
  }
  return check && failed ? 2 : 0;
}

cli::Register reg({"tasks", "list a scene's tasks (object, label, start, goal, tolerance); --check: free and connected",
                   "usage: lcnp tasks SCENE [--check] [--json]\n"
                   "       lcnp tasks --all [--check] [--json]\n\n"
                   "Lists the tasks of a scene file or library environment (e.g. peg-in-hole), or of every library\n"
                   "environment with --all: id, object, label (what makes the task hard: free-space, wall-slide,\n"
                   "gap, corner, peg-in-hole, clutter), start and goal poses (metres, degrees), tolerance, and the\n"
                   "obstacles the object would overlap at its start or goal (none for a well-posed task), then the\n"
                   "count per label.\n"
                   "--check builds each object's C-space on the scene's grid and reports per task \"free, connected\"\n"
                   "or the reason (the object overlaps an obstacle, the pose's cell is occupied, or no free cells join\n"
                   "start and goal); exit 2 when any task fails the check.",
                   {{"--json", 0}, {"--check", 0}, {"--all", 0}},
                   run});

} // namespace
