// The run commands: build the C-space, plan, step, run, improve, and stop or forget what ran.
#include "core/session/command.h"
#include "core/session/session_state.h"

#include "core/exec/runlog.h"

namespace lcnp {

namespace {
nlohmann::json ok() { return {{"ok", true}}; }
} // namespace

void addRunCommands(std::vector<CommandSpec>& out) {
  out.push_back({"build_cspace", CommandDomain::Push, CommandLane::Long, {},
                 "builds the C-space of the selected task's object (cached until the scene or grid changes)",
                 [](Session& s, const nlohmann::json&) -> nlohmann::json {
                   s.doBuildCSpace();
                   s.publish(SessionStatus::Idle);
                   return {{"ok", true}, {"cspace_ms", s.st_->cspace_ms}, {"occupied", s.st_->grid->occupiedCount()}};
                 }});
  out.push_back({"plan", CommandDomain::Push, CommandLane::Long,
                 {{"search", ArgType::String, false, "bfs or best (sets the search parameter first)"}},
                 "plans the nominal path from the task's start to its goal",
                 [](Session& s, const nlohmann::json& c) -> nlohmann::json {
                   if (c.contains("search")) s.setParam("search", c["search"]);
                   PlannedPath p = s.doPlan();
                   nlohmann::json w = nlohmann::json::array();
                   for (const Pose2& q : p.waypoints) w.push_back({q.x, q.y, radToDeg(q.theta)});
                   return {{"ok", true}, {"found", p.found}, {"reason", p.reason}, {"cells", p.cells.size()},
                           {"segments", p.segments.size()}, {"waypoints", w}, {"plan_ms", p.ms}};
                 }});
  out.push_back({"step", CommandDomain::Push, CommandLane::Long,
                 {{"n", ArgType::Integer, false, "cycles (default 1); stops early when the run ends", 1, 10000}},
                 "n sense–context–act cycles of the run (a run is set up first when there is none)",
                 [](Session& s, const nlohmann::json& c) -> nlohmann::json {
                   const long n = c.value("n", 1L);
                   nlohmann::json records = nlohmann::json::array();
                   long done = 0;
                   for (; done < n && !s.cancel_.cancelled(); ++done) {
                     if (done > 0 && isFinished(s.st_->status)) break;
                     records.push_back(toJson(s.doStep()));
                   }
                   return {{"ok", true}, {"record", records.empty() ? nlohmann::json() : records.back()},
                           {"steps", done}, {"status", statusName(s.st_->status)}, {"records", records}};
                 }});
  out.push_back({"run", CommandDomain::Push, CommandLane::Long, {}, "runs the task to its end (or a pause / cancel)",
                 [](Session& s, const nlohmann::json&) -> nlohmann::json {
                   return {{"ok", true}, {"metrics", toJson(s.doRun())}};
                 },
                 /*resumes=*/true});
  out.push_back({"improve", CommandDomain::Push, CommandLane::Long,
                 {{"rounds", ArgType::Integer, false, "verify–mark–replan rounds", 1, 1000},
                  {"seeds", ArgType::Integer, false, "simulated runs per round", 1, 100000},
                  {"holdout", ArgType::Integer, false, "held-out seeds for the final check", 0, 100000},
                  {"mode", ArgType::String, false, "avoid, wall or both"},
                  {"way", ArgType::String, false, "marks (ways 1, 2 with mode), deform (way 3) or multigrid (way 4)"}},
                 "§4.2.7 path improvement on the selected task (docs/path-improvement.md)",
                 [](Session& s, const nlohmann::json& c) -> nlohmann::json {
                   ImproveOptions o;
                   o.rounds = c.value("rounds", o.rounds);
                   o.seeds = c.value("seeds", o.seeds);
                   o.holdout_seeds = c.value("holdout", o.holdout_seeds);
                   if (c.contains("mode") && !parseImproveMode(c["mode"].get<std::string>(), o.mode))
                     throw InputError("", "/mode", "mode must be avoid, wall or both");
                   if (c.contains("way") && !parseImproveWay(c["way"].get<std::string>(), o.way))
                     throw InputError("", "/way", "way must be marks, deform or multigrid");
                   nlohmann::json r = toJson(s.doImprove(o, {}));
                   r["ok"] = true;
                   return r;
                 }});
  CommandSpec accept{"accept_snap", CommandDomain::Push, CommandLane::Long, {},
                      "moves a start or goal inside an obstacle to the pose the planner would snap it to (builds the "
                      "C-space first) and accepts it; moving the pose again clears that",
                      [](Session& s, const nlohmann::json&) { return s.doAcceptSnap(); }};
  accept.edits_scene = true;  // the studio moves its own task (ui/script.cpp accept_snap)
  out.push_back(accept);
  out.push_back({"reset", CommandDomain::Push, CommandLane::Queued, {},
                 "drops the run (keeps the C-space, path and controllers); the next step starts from the start",
                 [](Session& s, const nlohmann::json&) { return s.reset(), ok(); }});
  out.push_back({"clear_controllers", CommandDomain::Any, CommandLane::Queued, {},
                 "forgets the learned controllers (kept across runs otherwise)",
                 [](Session& s, const nlohmann::json&) { return s.clearControllers(), ok(); }});
  out.push_back({"pause", CommandDomain::Any, CommandLane::Immediate, {}, "stops a run after its current cycle",
                 [](Session& s, const nlohmann::json&) { return s.pause(), ok(); }});
  out.push_back({"cancel", CommandDomain::Any, CommandLane::Immediate, {},
                 "stops whatever runs (C-space build, planning, run, car run) and drops queued work",
                 [](Session& s, const nlohmann::json&) { return s.cancel(), ok(); }});
  out.push_back({"estop", CommandDomain::Any, CommandLane::Immediate, {},
                 "stops the arm now (the live World's emergency stop) and pauses the run",
                 [](Session& s, const nlohmann::json&) -> nlohmann::json {
                   const bool live = s.liveWorld() != nullptr;
                   s.emergencyStop();
                   return {{"ok", true}, {"live", live}, {"status", s.backendStatus()}};
                 }});
  for (CommandSpec& c : out)
    if (c.name == "plan" || c.name == "step" || c.name == "run") c.needs_free_poses = true;
}

} // namespace lcnp
