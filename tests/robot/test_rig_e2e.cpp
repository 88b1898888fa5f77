// End to end over loopback: the virtual rig (35 Hz Puma, its own pushing simulator, frames from the
// camera under the table) and a Session with the "rig" backend run the thesis's §5.4 kinds of task
// with vision in the loop — a translation, a rotation and a task along walls — over several seeds,
// beside SimWorld runs of the same tasks; and the faults that must stop a run.
#include "rig_test_util.h"

#include "core/robot/rig_protocol.h"
#include "core/session/session.h"

#include <gtest/gtest.h>

#include <cstdio>

using namespace lcnp;
using namespace lcnp::test;

namespace {

constexpr double kFast = 1000;  // simulated seconds per wall second

struct TaskCase {
  const char* scene;
  const char* task;
  const char* kind;
  size_t min_contexts = 1;  // contexts the rig runs must meet (> 1: the object touched walls)
};

bool withinGoal(const Task& t, const Pose2& p) {
  return std::hypot(p.x - t.goal.x, p.y - t.goal.y) <= t.tolerance.position &&
         std::abs(wrapPi(p.theta - t.goal.theta)) <= t.tolerance.theta;
}

void prepare(Session& s, const std::string& scene, const std::string& task, int seed) {
  s.loadScene(scene);
  s.selectTask(task);
  s.setParam("seed", seed);
  s.setParam("max_steps", 250);
}

} // namespace

class RigTask : public ::testing::TestWithParam<TaskCase> {};

TEST_P(RigTask, SucceedsWithVisionInTheLoopOverThreeSeeds) {
  const TaskCase tc = GetParam();
  const int seeds[] = {1, 2, 3};
  const Scene scene = libraryScene(tc.scene);
  const Task& task = *scene.findTask(tc.task);
  int rig_ok = 0, sim_ok = 0;
  double rig_pushes = 0, sim_pushes = 0;
  for (int seed : seeds) {
    auto rig = startRig(scene, tc.task, uint64_t(seed), kFast);
    Session s;
    prepare(s, tc.scene, tc.task, seed);
    s.setBackend("rig", {{"address", rig->address()}});
    RunMetrics m = s.run();
    const Pose2 truth = rig->objectPose();  // judged on the rig's truth, not on the camera's estimate
    const bool ok = m.success && withinGoal(task, truth);
    EXPECT_TRUE(ok) << tc.task << " seed " << seed << ": " << m.failure << " (true pose " << truth.x << ", " << truth.y
                    << ", " << radToDeg(truth.theta) << " deg)";
    EXPECT_EQ(rig->trajectoriesAccepted(), m.steps) << "one trajectory per push";
    EXPECT_GE(m.contexts_seen.size(), tc.min_contexts) << "seed " << seed;
    EXPECT_EQ(s.backendStatus()["kind"], "rig");
    rig_ok += ok;
    rig_pushes += m.steps;

    Session sim;  // the same task in SimWorld (thesis error models)
    prepare(sim, tc.scene, tc.task, seed);
    RunMetrics ms = sim.run();
    sim_ok += ms.success;
    sim_pushes += ms.steps;
  }
  const int n = int(std::size(seeds));
  std::printf("{\"e2e\": \"%s\", \"scene\": \"%s\", \"task\": \"%s\", \"seeds\": %d, \"rig_success\": %d, "
              "\"rig_mean_pushes\": %.1f, \"sim_success\": %d, \"sim_mean_pushes\": %.1f}\n",
              tc.kind, tc.scene, tc.task, n, rig_ok, rig_pushes / n, sim_ok, sim_pushes / n);
}

INSTANTIATE_TEST_SUITE_P(Section54, RigTask,
                         ::testing::Values(TaskCase{"open-table", "l-translate", "translation"},
                                           TaskCase{"open-table", "l-rotate", "rotation"},
                                           TaskCase{"wall-sequence", "wall-1", "along-walls", 2},
                                           TaskCase{"wall-slide", "slide-above", "slide-along-a-wall", 2}),
                         [](const ::testing::TestParamInfo<TaskCase>& i) {
                           std::string n = i.param.task;
                           for (char& c : n)
                             if (c == '-') c = '_';
                           return n;
                         });

TEST(RigEndToEnd, TheLinkDroppedMidPushStopsTheArmAndFailsTheRunWithTheReason) {
  const Scene scene = libraryScene("open-table");
  RigFaults f;
  f.drop_link_after_pushes = 2;
  auto rig = startRig(scene, "l-translate", 1, 200, f);
  Session s;
  prepare(s, "open-table", "l-translate", 1);
  s.setBackend("rig", {{"address", rig->address()}});
  RunMetrics m = s.run();
  EXPECT_FALSE(m.success);
  EXPECT_TRUE(contains(m.failure, "link")) << m.failure;
  EXPECT_TRUE(contains(m.failure, "mid-push")) << m.failure;
  EXPECT_EQ(m.steps, 2) << "the third push was the one cut off";
  // the rig stopped its arm where it was: mid-push, the tip still down at the object
  EXPECT_TRUE(eventually([&] { return !rig->moving(); }, 500));
  const double h0 = rig->tipInTable().z();
  EXPECT_LT(h0, scene.findObject("L")->height) << "stopped in the middle of the push";
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_NEAR(rig->tipInTable().z(), h0, 1e-12) << "and stays stopped";
  bool noted = false;
  for (auto& x : rig->faults()) noted |= contains(x, "link lost");
  EXPECT_TRUE(noted);
}

TEST(RigEndToEnd, StaleFramesMeanNoPushIsSentAndTheRunSaysSo) {
  const Scene scene = libraryScene("open-table");
  RigFaults f;
  f.stale_frames_after = 20;  // the camera freezes some pushes into the run
  auto rig = startRig(scene, "l-translate", 1, 200, f);
  Session s;
  prepare(s, "open-table", "l-translate", 1);
  s.setBackend("rig", {{"address", rig->address()}});
  RunMetrics m = s.run();
  EXPECT_FALSE(m.success);
  EXPECT_TRUE(contains(m.failure, "stale camera frame")) << m.failure;
  // no push went out after the camera froze
  ASSERT_GE(rig->trajectoriesAtFirstStaleFrame(), 1) << "it froze some pushes into the run";
  EXPECT_EQ(rig->trajectoriesAccepted(), rig->trajectoriesAtFirstStaleFrame());
  EXPECT_LE(m.steps, rig->trajectoriesAccepted());
  const int64_t n = rig->trajectoriesAccepted();
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(rig->trajectoriesAccepted(), n);
  EXPECT_FALSE(rig->moving());
}

TEST(RigEndToEnd, TheNextRunReconnectsAfterTheRigRestarts) {
  const Scene scene = libraryScene("open-table");
  auto rig = startRig(scene, "l-translate", 1, kFast);
  const int port = rig->port();
  Session s;
  prepare(s, "open-table", "l-translate", 1);
  s.setBackend("rig", {{"address", rig->address()}});
  s.setParam("max_steps", 3);
  RunMetrics m1 = s.run();
  EXPECT_EQ(m1.steps, 3);
  EXPECT_TRUE(contains(m1.failure, "3 pushes")) << m1.failure;
  rig.reset();  // the rig process goes away ...
  s.reset();
  RunMetrics down = s.run();
  EXPECT_FALSE(down.success);
  EXPECT_TRUE(contains(down.failure, "cannot connect")) << down.failure;
  rig = startRig(scene, "l-translate", 1, kFast, {}, port);  // ... and is started again
  s.reset();
  s.setParam("max_steps", 250);
  RunMetrics m2 = s.run();
  EXPECT_TRUE(m2.success) << m2.failure;
  EXPECT_TRUE(withinGoal(*scene.findTask("l-translate"), rig->objectPose()));
  EXPECT_EQ(rig->connections(), 1);
}

TEST(RigEndToEnd, SessionEmergencyStopStopsTheArm) {
  const Scene scene = libraryScene("open-table");
  auto rig = startRig(scene, "l-translate", 1, 2);  // slow: the stop lands mid-motion
  Session s;
  prepare(s, "open-table", "l-translate", 1);
  s.setBackend("rig", {{"address", rig->address()}});
  s.postRun();
  ASSERT_TRUE(eventually([&] { return rig->moving(); }, 10000));
  s.emergencyStop();
  EXPECT_TRUE(eventually([&] { return !rig->moving(); }, 500)) << "the arm stops at once";
  EXPECT_TRUE(rig->estopped());
  const Joints q = rig->joints();
  ASSERT_TRUE(eventually([&] { return !s.busy(); }, 5000));
  EXPECT_TRUE(rig->joints().isApprox(q)) << "and does not move again";
  auto snap = s.snapshot();
  EXPECT_EQ(snap->status, SessionStatus::Failed);
  EXPECT_TRUE(contains(snap->metrics.failure, "e-stop")) << snap->metrics.failure;
  nlohmann::json st = s.backendStatus();
  EXPECT_EQ(st["backend"], "rig");
  EXPECT_TRUE(st["estop"].get<bool>());
}

TEST(RigEndToEnd, TheSessionSwitchesBetweenSimAndRigWithoutARestart) {
  const Scene scene = libraryScene("open-table");
  auto rig = startRig(scene, "l-translate", 1, kFast);
  Session s;
  prepare(s, "open-table", "l-translate", 1);
  s.setParam("max_steps", 2);
  s.run();
  EXPECT_EQ(s.liveWorld()->kind(), "sim");
  EXPECT_EQ(s.snapshot()->backend, "sim");
  s.setBackend("rig", {{"address", rig->address()}});
  s.run();
  EXPECT_EQ(s.liveWorld()->kind(), "rig");
  EXPECT_EQ(s.snapshot()->backend, "rig");
  EXPECT_EQ(rig->trajectoriesAccepted(), 2);
  EXPECT_EQ(s.backendStatus()["link"], "up");
  s.setBackend("sim");
  s.run();
  EXPECT_EQ(s.liveWorld()->kind(), "sim");
  EXPECT_EQ(rig->trajectoriesAccepted(), 2) << "the sim run did not touch the rig";
}

TEST(RigEndToEnd, BadRigOptionsAreInputErrors) {
  Session s;
  s.loadScene("open-table");
  EXPECT_NO_THROW(s.setBackend("rig", {{"address", "127.0.0.1:1"}}));
  // refused when chosen (not at the first step, which left the session stuck)
  EXPECT_THROW(s.setBackend("rig", {{"address", "nowhere"}}), InputError);
  EXPECT_THROW(s.setBackend("rig", {{"adress", rigDefaultAddress()}}), InputError);
  EXPECT_EQ(s.snapshot()->backend, "rig");  // the last good choice holds
  auto names = Session::backends();
  EXPECT_NE(std::find(names.begin(), names.end(), "rig"), names.end());
}
