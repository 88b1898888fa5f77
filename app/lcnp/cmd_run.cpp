// lcnp run: one LCNP run of a scene's task in the simulator under the error models (§4.2.5).
#include "app/lcnp/cli.h"
#include "app/lcnp/cli_session.h"
#include "core/robot/rig_protocol.h"
#include "core/session/session.h"
#include "core/util/error.h"

#include <cstdio>
#include <iostream>

using namespace lcnp;
using nlohmann::json;

namespace {

// Exit codes of `lcnp run` (also in its --help and the README): scripts can tell the outcomes apart.
constexpr int kRunSucceeded = 0;
constexpr int kRunFailed = 1;      // the task was not done (no path, gave up, out of steps, …)
constexpr int kRunRigFault = 3;    // the rig stopped the run: lost link, stale camera, a refused or rejected push, e-stop

bool rigFault(const RunMetrics& m) { return m.failure.rfind("world fault: ", 0) == 0; }
int exitCodeOf(const RunMetrics& m) { return m.success ? kRunSucceeded : rigFault(m) ? kRunRigFault : kRunFailed; }

// Several seeds (and with --task all every task): the controllers learned in one run are kept for
// the next runs of the same object, as in the thesis's Fig. 4-32.
int batch(Session& s, const cli::Args& a, long seeds) {
  auto snap = s.snapshot();
  std::vector<std::string> tasks;
  if (a.str("--task") == "all")
    for (const Task& t : snap->scene->tasks) tasks.push_back(t.id);
  else
    tasks.push_back(snap->task_id);
  const int seed0 = snap->params["seed"].get<int>();
  json runs = json::array();
  std::vector<RunMetrics> all;
  int code = kRunSucceeded;  // the worst outcome: a rig fault, then a failed task
  for (const std::string& id : tasks) {
    s.selectTask(id);
    for (long k = 0; k < seeds; ++k) {
      s.setParam("seed", seed0 + int(k));
      s.reset();
      RunMetrics m = s.run();
      all.push_back(m);
      if (exitCodeOf(m) == kRunRigFault || (exitCodeOf(m) == kRunFailed && code == kRunSucceeded)) code = exitCodeOf(m);
      runs.push_back({{"task", id}, {"seed", seed0 + int(k)}, {"success", m.success}, {"steps", m.steps},
                      {"pusher_distance", m.pusher_distance}, {"replans", m.replans},
                      {"contexts_seen", m.contexts_seen.size()}, {"controllers_built", m.controllers_built},
                      {"final_error", {{"position", m.final_position_error}, {"theta_deg", radToDeg(m.final_theta_error)}}},
                      {"wall_ms", m.wall_ms}, {"failure", m.failure.empty() ? json() : json(m.failure)}});
      if (!a.json())
        std::printf("%-22s seed %-4d %-7s %4d pushes %2d replans %6.0f ms%s%s\n", id.c_str(), seed0 + int(k),
                    m.success ? "ok" : "FAILED", m.steps, m.replans, m.wall_ms, m.failure.empty() ? "" : "  ",
                    m.failure.c_str());
    }
  }
  BatchSummary b = summarize(all);
  json out = {{"scene", snap->scene->name}, {"runs", b.runs}, {"successes", b.successes},
              {"success_rate", b.successRate()}, {"mean_steps", b.mean_steps},
              {"mean_pusher_distance", b.mean_pusher_distance}, {"mean_replans", b.mean_replans},
              {"free_space_only", snap->params["free_space_only"]}, {"profile", snap->profile},
              {"profile_changes", s.snapshot()->profile_changes}, {"results", runs}};
  if (a.json()) cli::printJson(out);
  else std::printf("%s: %d/%d runs succeeded (%.1f %%), mean %.1f pushes (profile %s)\n", snap->scene->name.c_str(),
                   b.successes, b.runs, 100 * b.successRate(), b.mean_steps, snap->profile.c_str());
  return code;
}

int run(const cli::Args& a) {
  Session s;
  s.loadScene(cli::sceneArgument(a));
  if (auto t = a.opt("--task"); t && *t != "all") s.selectTask(*t);
  cli::applyProfileFlag(s, a);
  cli::applyParamsFlag(s, a);
  cli::setIntParamIfGiven(s, a, "--seed", "seed");
  cli::setIntParamIfGiven(s, a, "--max-steps", "max_steps");
  if (a.has("--free-space-only")) s.setParam("free_space_only", true);
  if (a.has("--intermediate-points")) s.setParam("intermediate_points", true);
  // --backend sim|rig, --rig HOST:PORT: the same engine on the virtual or a real rig (docs/rig-protocol.md)
  const std::string backend = a.str("--backend", a.has("--rig") ? "rig" : "sim");
  if (backend != "sim" && backend != "rig") throw InputError("", "", "--backend expects sim or rig, got '" + backend + "'");
  if (a.has("--rig") && backend != "rig") throw InputError("", "", "--rig HOST:PORT goes with --backend rig");
  if (a.has("--camera-pixel-mm") && backend != "rig") throw InputError("", "", "--camera-pixel-mm goes with --backend rig");
  if (backend == "rig") {
    json opts = {{"address", a.str("--rig", rigDefaultAddress())}};
    if (a.has("--camera-pixel-mm")) opts["camera_pixel_mm"] = a.num("--camera-pixel-mm", 5.0);
    s.setBackend("rig", opts);
  }
  const long seeds = a.integer("--seeds", 1);
  if (seeds < 1 || seeds > 100000) throw InputError("", "", "--seeds expects a count from 1 to 100000");
  if (seeds > 1 || a.str("--task") == "all") return batch(s, a, seeds);
  RunMetrics m = s.run();
  auto snap = s.snapshot();
  if (auto log = a.opt("--log")) writeRunLog(*log, s.runLog(), {{"profile", snap->profile}, {"changes", snap->profile_changes}});
  json out = {{"scene", snap->scene ? snap->scene->name : ""},
              {"task", snap->task_id},
              {"seed", snap->params["seed"]},
              {"profile", snap->profile},
              {"profile_changes", snap->profile_changes},
              {"free_space_only", snap->params["free_space_only"]},
              {"success", m.success},
              {"declared_success", m.declared_success},
              {"steps", m.steps},
              {"pusher_distance", m.pusher_distance},
              {"contexts_seen", m.contexts_seen.size()},
              {"controllers_built", m.controllers_built},
              {"replans", m.replans},
              {"final_error", {{"position", m.final_position_error}, {"theta_deg", radToDeg(m.final_theta_error)}}},
              {"sensed_error", {{"position", m.sensed_position_error}, {"theta_deg", radToDeg(m.sensed_theta_error)}}},
              {"wall_ms", m.wall_ms},
              {"cspace_ms", snap->cspace_ms},
              {"failure", m.failure.empty() ? json() : json(m.failure)},
              {"metrics", toJson(m)}};
  if (a.json()) {
    cli::printJson(out);
  } else {
    std::printf("%s / %s (seed %d%s): %s after %d pushes, %.3f m of pusher travel\n",
                out["scene"].get<std::string>().c_str(), snap->task_id.c_str(), snap->params["seed"].get<int>(),
                m.success ? "" : "", m.success ? "SUCCESS" : "FAILED", m.steps, m.pusher_distance);
    std::printf("%s\n", cli::profileLine(s).c_str());
    std::printf("contexts seen %zu, controllers built %d, replans %d, wall %.0f ms\n", m.contexts_seen.size(),
                m.controllers_built, m.replans, m.wall_ms);
    // Only a simulation knows the true pose; on hardware the figure is the camera's estimate.
    std::printf("final error (%s): %.1f mm, %.1f deg\n", snap->true_pose ? "true pose" : "camera's estimate",
                1000 * m.final_position_error,
                radToDeg(m.final_theta_error));
    if (!m.failure.empty()) std::printf("failure: %s\n", m.failure.c_str());
  }
  return exitCodeOf(m);
}

cli::Register reg({"run", "run LCNP on a scene's task in the simulator with the thesis error models",
                   "usage: lcnp run SCENE [--task ID|all] [--seed S] [--seeds N] [--max-steps N] [--log FILE]\n"
                   "                [--profile default|thesis|calibrated] [--free-space-only] [--intermediate-points]\n"
                   "                [--params JSON] [--backend sim|rig] [--rig HOST:PORT] [--camera-pixel-mm X] [--json]\n\n"
                   "Plans the nominal path, learns context controllers on demand and pushes the object to the\n"
                   "goal under the error models (±10° push direction, 1 cm position ball, ±10° angle unless the\n"
                   "scene says otherwise). --free-space-only runs the free-space controller alone along the\n"
                   "same path (the thesis's baseline). --intermediate-points adds §3.4's intermediate points to\n"
                   "every plan: long segments split, an approach point before each turn, no two waypoints\n"
                   "closer than the sensing ball's diameter (param intermediate_spacing: the longest gap).\n"
                   "--log writes one JSON record per cycle (JSON Lines).\n"
                   "--profile starts the parameters from a named set (thesis: the thesis's own protocol;\n"
                   "calibrated: the simulator fitted to the real pushes; default: today's); --params sets\n"
                   "engine parameters on top, e.g. '{\"k\": 5, \"push_levels\": 1}'. The answer and the\n"
                   "log's first line name the profile and every parameter changed on top of it.\n"
                   "Success is judged on the TRUE pose against the task tolerance. --seeds N (or --task all)\n"
                   "runs seeds S … S+N-1 of each task and prints the success rate; controllers learned in one\n"
                   "run are kept for the next runs of the same object.\n"
                   "--backend rig (or --rig HOST:PORT, default " + rigDefaultAddress() +
                       ") senses through the rig's camera and\n"
                   "pushes with its Puma (see lcnp-rig and docs/rig-protocol.md); success is then judged on the\n"
                   "camera's estimate, as the true pose is not known; a rig fault stops the run and its\n"
                   "message says what the arm did (stopped, at rest, or stopped by the rig on a lost link).\n"
                   "--camera-pixel-mm X: the rig's camera has X mm pixels (lcnp-rig --camera-pixel-mm X; §5.4: 5);\n"
                   "the recognizer derives its parameters from that pixel size.\n\n"
                   "Exit codes: 0 the task succeeded (with --seeds/--task all: every run did); 1 the task\n"
                   "failed (no path, gave up, out of steps); 2 bad input; 3 a rig fault stopped a run (lost\n"
                   "link, stale camera, a refused or rejected push, e-stop); 4 an internal error.",
                   {{"--task", 1}, {"--seed", 1}, {"--seeds", 1}, {"--max-steps", 1}, {"--log", 1}, {"--free-space-only", 0},
                    {"--intermediate-points", 0}, {"--params", 1}, {"--profile", 1}, {"--backend", 1}, {"--rig", 1},
                    {"--camera-pixel-mm", 1}, {"--json", 0}},
                   run});

} // namespace
