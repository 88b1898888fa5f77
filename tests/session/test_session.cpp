#include "core/session/session.h"
#include "core/geom/polygon.h"
#include "core/util/error.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <thread>

using namespace lcnp;

namespace {
// Small, quick settings: a coarse grid, one push length, no noise where a test needs exact figures.
void quick(Session& s) {
  s.setParams({{"grid_nx", 64}, {"grid_ny", 64}, {"grid_nt", 36}, {"push_levels", 1}, {"k", 2}, {"l", 3}});
}
} // namespace

TEST(Params, DeclaredOnceWithRangesAndJson) {
  const auto& specs = paramSpecs();
  ASSERT_GT(specs.size(), 20u);
  for (const char* n : {"grid_nx", "grid_ny", "grid_nt", "search", "k", "l", "push_length", "theta_max_deg",
                        "push_direction_error_deg", "position_error", "theta_error_deg", "eps_p", "eps_g",
                        "max_steps", "max_tries", "mu_c", "support", "response"})
    EXPECT_NE(findParam(n), nullptr) << n;
  Params p;
  EXPECT_EQ(p.integer("k"), 4);
  EXPECT_EQ(p.integer("l"), 5);
  EXPECT_DOUBLE_EQ(p.num("push_length"), 0.02);
  EXPECT_DOUBLE_EQ(p.num("theta_max_deg"), 60);
  p.set("k", 6);
  EXPECT_EQ(p.integer("k"), 6);
  EXPECT_THROW(p.set("k", 0), InputError);
  EXPECT_THROW(p.set("k", 2.5), InputError);
  EXPECT_THROW(p.set("search", "dfs"), InputError);
  EXPECT_THROW(p.set("nope", 1), InputError);
  EXPECT_THROW(p.fromJson({{"l", 3}, {"k", -1}}), InputError);
  EXPECT_EQ(p.integer("l"), 5);  // all or none
  Params q;
  q.fromJson(p.toJson());
  EXPECT_TRUE(q == p);
  nlohmann::json specsJson = paramSpecsJson();
  EXPECT_EQ(specsJson.size(), specs.size());
  EXPECT_EQ(specsJson[0]["name"], specs[0].name);
  EXPECT_TRUE(specsJson[0].contains("min"));
  ControllerParams cp = controllerParamsOf(p);
  EXPECT_EQ(cp.actions.k, 6);
  EXPECT_NEAR(cp.actions.theta_max, degToRad(60), 1e-12);
}

TEST(Session, LoadsSceneSelectsFirstTaskAndPlans) {
  Session s;
  EXPECT_EQ(s.snapshot()->status, SessionStatus::Empty);
  s.loadScene("peg-in-hole");
  auto snap = s.snapshot();
  ASSERT_TRUE(snap->scene);
  EXPECT_EQ(snap->task_id, snap->scene->tasks.front().id);
  EXPECT_EQ(s.params().integer("grid_nx"), snap->scene->grid.nx);  // the scene's grid is adopted
  quick(s);
  PlannedPath p = s.plan();
  EXPECT_TRUE(p.found) << p.reason;
  snap = s.snapshot();
  EXPECT_TRUE(snap->has_cspace);
  EXPECT_TRUE(snap->has_path);
  EXPECT_EQ(snap->grid.nx, 64);
  EXPECT_THROW(s.selectTask("no-such-task"), InputError);
  EXPECT_EQ(s.snapshot()->task_id, snap->task_id);  // unchanged after bad input
  EXPECT_THROW(s.loadScene("/nonexistent/scene.json"), InputError);
}

TEST(Session, EditsInvalidateThePath) {
  Session s;
  s.loadScene("peg-in-hole");
  quick(s);
  ASSERT_TRUE(s.plan().found);
  Obstacle o;
  o.id = "new-block";
  o.polygon.outer = {{0.05, 0.25}, {0.09, 0.25}, {0.09, 0.29}, {0.05, 0.29}};
  s.addObstacle(o);
  EXPECT_FALSE(s.snapshot()->has_path);
  EXPECT_FALSE(s.snapshot()->has_cspace);
  EXPECT_EQ(s.snapshot()->scene->obstacles.back().id, "new-block");
  s.moveObstacle("new-block", {0.01, 0});
  EXPECT_NEAR(s.snapshot()->scene->obstacles.back().polygon.outer[0].x, 0.06, 1e-12);
  s.removeObstacle("new-block");
  EXPECT_THROW(s.removeObstacle("new-block"), InputError);
  s.setGoal({0.1, 0.25, 0});
  EXPECT_NEAR(s.snapshot()->task.goal.x, 0.1, 1e-12);
  EXPECT_THROW(s.setGoal({5, 5, 0}), InputError);
}

TEST(Session, StepsAndSnapshotsStayImmutable) {
  Session s;
  s.loadScene("open-table");
  quick(s);
  LogRecord a = s.step();
  EXPECT_EQ(a.cycle, 1);
  auto first = s.snapshot();
  ASSERT_TRUE(first->has_run);
  size_t trail = first->trail.size();
  EXPECT_GE(first->context, 0);
  EXPECT_GT(first->table_size, 0u);
  EXPECT_TRUE(first->true_pose.has_value());
  s.step();
  s.step();
  auto later = s.snapshot();
  EXPECT_GT(later->version, first->version);
  EXPECT_EQ(first->trail.size(), trail);  // an old snapshot never changes
  EXPECT_EQ(later->trail.size(), trail + 2);
  nlohmann::json j = toJson(*later);
  EXPECT_EQ(j["run"]["trail"].size(), later->trail.size());
  EXPECT_TRUE(j["run"]["context_bits"].is_object());
  s.reset();
  EXPECT_FALSE(s.snapshot()->has_run);
}

TEST(Session, RunOffThreadCanBeWatchedAndCancelled) {
  Session s;
  s.loadScene("open-table");
  quick(s);
  s.setParam("max_steps", 100000);
  s.setParam("max_tries", 10000);
  s.setParam("max_replans", 1000);
  s.setGoal({0.4, 0.4, 0});  // far enough to take a while
  s.postRun();
  // Snapshots are readable while the worker runs.
  uint64_t v0 = s.snapshot()->version;
  auto t0 = std::chrono::steady_clock::now();
  while (s.snapshot()->version < v0 + 3 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(20))
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_TRUE(s.busy() || s.snapshot()->metrics.finished);
  auto t1 = std::chrono::steady_clock::now();
  EXPECT_EQ(s.params().integer("max_tries"), 10000);  // reads never wait for the running job
  EXPECT_LT(std::chrono::steady_clock::now() - t1, std::chrono::milliseconds(200));
  s.cancel();
  s.waitIdle();
  EXPECT_FALSE(s.busy());
  auto snap = s.snapshot();
  EXPECT_TRUE(snap->status == SessionStatus::Paused || snap->status == SessionStatus::Succeeded || snap->status == SessionStatus::Failed) << snap->status;
  // The engine state is kept: a step continues the same run.
  int cycles = snap->metrics.cycles;
  if (!snap->metrics.finished) {
    s.step();
    EXPECT_EQ(s.snapshot()->metrics.cycles, cycles + 1);
  }
}

TEST(Session, PauseStopsAfterTheCurrentCycle) {
  Session s;
  s.loadScene("open-table");
  quick(s);
  s.postRun();
  s.pause();  // may land before the run starts: the run then clears it and goes on; so pause again
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  s.pause();
  s.waitIdle();
  auto snap = s.snapshot();
  EXPECT_TRUE(snap->status == SessionStatus::Paused || snap->metrics.finished) << snap->status;
}

TEST(Session, JsonCommands) {
  Session s;
  nlohmann::json r = s.execute({{"cmd", "load"}, {"path", "gap"}});
  EXPECT_TRUE(r["ok"].get<bool>());
  s.execute({{"cmd", "set_params"}, {"values", {{"grid_nx", 64}, {"grid_ny", 64}, {"grid_nt", 36}}}});
  nlohmann::json p = s.execute({{"cmd", "plan"}});
  EXPECT_TRUE(p["found"].get<bool>());
  EXPECT_GT(p["waypoints"].size(), 1u);
  nlohmann::json params = s.execute({{"cmd", "params"}});
  EXPECT_EQ(params["values"]["grid_nx"], 64);
  EXPECT_THROW(s.execute({{"cmd", "fly"}}), InputError);
  EXPECT_THROW(s.execute({{"cmd", "set_param"}, {"name", "k"}, {"value", "many"}}), InputError);
  nlohmann::json wall = {{"from", {0.05, 0.05}}, {"to", {0.1, 0.05}}};
  nlohmann::json obstacle = {{"id", "w"}, {"wall", wall}};
  s.execute({{"cmd", "add_obstacle"}, {"obstacle", obstacle}});
  EXPECT_EQ(s.snapshot()->scene->obstacles.back().id, "w");
  // A posted bad command reports in the snapshot instead of throwing.
  s.post({{"cmd", "select_task"}, {"id", "nope"}});
  s.waitIdle();
  EXPECT_EQ(s.snapshot()->status, SessionStatus::Error);
  EXPECT_NE(s.snapshot()->message.find("nope"), std::string::npos);
  // the built-in backends, sorted (other tests in this binary may register more: the registry is global)
  const std::vector<std::string> backends = Session::backends();
  EXPECT_TRUE(std::is_sorted(backends.begin(), backends.end()));
  for (const char* b : {"rig", "sim"}) EXPECT_NE(std::find(backends.begin(), backends.end(), b), backends.end()) << b;
  EXPECT_THROW(s.setBackend("puma"), InputError);
}

TEST(Session, SameSeedSameRunInFreshSessions) {
  auto once = [] {
    Session s;
    s.loadScene("open-table");
    quick(s);
    s.setParam("seed", 42);
    s.setParam("max_steps", 25);
    s.run();
    std::vector<LogRecord> log = s.runLog();
    for (auto& r : log) r.t = 0;
    return toJsonLines(log);
  };
  std::string a = once(), b = once();
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, b);
}

TEST(Session, EditingTheSceneKeepsUserParametersLoadingAnotherAdoptsItsOwn) {
  Session s;
  s.loadScene("gap");
  const int scene_nx = s.params().integer("grid_nx");
  s.setParam("grid_nx", scene_nx == 64 ? 96 : 64);
  const int user_nx = s.params().integer("grid_nx");
  Scene edited = *s.snapshot()->scene;
  ASSERT_FALSE(edited.obstacles.empty());
  edited.obstacles.pop_back();
  s.setScene(edited);  // an edit of the same scene, as the studio's editor sends it
  EXPECT_EQ(s.params().integer("grid_nx"), user_nx);
  s.loadScene("open-table");
  Scene other = *s.snapshot()->scene;
  EXPECT_EQ(s.params().integer("grid_nx"), other.grid.nx);
}

TEST(Session, RunsNeverCommandAPushStartingInsideAnObstacle) {
  Session s;
  s.loadScene("wall-slide");
  quick(s);
  s.setParam("max_steps", 300);
  s.run();
  auto snap = s.snapshot();
  int pushes = 0;
  for (const LogRecord& r : s.runLog()) {
    if (!r.push) continue;
    ++pushes;
    for (const Obstacle& o : snap->scene->obstacles)
      EXPECT_FALSE(pointInPolygon(o.polygon, r.push->start)) << "cycle " << r.cycle << " starts inside " << o.id;
  }
  EXPECT_GT(pushes, 0);
}

TEST(SimWorld, RefusesAPushWhoseStartLiesInsideAnObstacle) {
  SimWorldConfig c;
  c.obstacles.push_back(Polygon{{{0.1, 0.1}, {0.2, 0.1}, {0.2, 0.2}, {0.1, 0.2}}, {}});
  SimWorld w([](const Pose2& p, const PushAction&) { PushResult r; r.before = r.after = p; return r; }, {0.3, 0.3, 0}, c);
  EXPECT_TRUE(w.refuses({{0.15, 0.15}, {0.01, 0}}).has_value());
  EXPECT_FALSE(w.refuses({{0.25, 0.15}, {0.01, 0}}).has_value());
}
