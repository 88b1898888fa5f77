// Every failed command leaves the session usable: a bad rig address (refused when the backend is
// chosen), a World that cannot be made, an unreachable rig, a rejected parameter, a plan with no
// path. Afterwards cancel, reset and a backend switch work, and the next step runs.
#include "core/session/session.h"
#include "core/util/error.h"

#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <thread>

using namespace lcnp;

namespace {

void quick(Session& s) {
  s.setParams({{"grid_nx", 64}, {"grid_ny", 64}, {"grid_nt", 36}, {"push_levels", 1}, {"k", 2}, {"l", 3}});
}

bool working(SessionStatus st) { return isWorking(st); }

SessionStatus waitSettled(Session& s, double timeout_s = 30) {
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < std::chrono::duration<double>(timeout_s)) {
    if (!s.busy() && !working(s.snapshot()->status)) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return s.snapshot()->status;
}

// cancel, reset, a switch back to sim and one step: what a user does after a failure.
void expectUsable(Session& s) {
  EXPECT_FALSE(working(s.snapshot()->status)) << s.snapshot()->status;
  EXPECT_NO_THROW(s.cancel());
  EXPECT_NO_THROW(s.reset());
  EXPECT_EQ(s.snapshot()->status, SessionStatus::Idle);
  EXPECT_NO_THROW(s.setBackend("sim"));
  EXPECT_EQ(s.snapshot()->backend, "sim");
  LogRecord r;
  ASSERT_NO_THROW(r = s.step());
  EXPECT_NE(r.outcome, "fail") << r.note;
  EXPECT_NE(s.snapshot()->status, SessionStatus::Error);
}

} // namespace

TEST(SessionFailures, BadRigAddressIsRefusedWhenTheBackendIsChosen) {
  Session s;
  s.loadScene("peg-in-hole");
  quick(s);
  for (const char* bad : {"nonsense", "127.0.0.1", ":7650", "127.0.0.1:", "127.0.0.1:0", "127.0.0.1:70000",
                          "127.0.0.1:76x0", "evil host:7650", "a/b:7650"}) {
    try {
      s.setBackend("rig", {{"address", bad}});
      ADD_FAILURE() << bad << " was accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.json_path, "/options/address") << bad;
      EXPECT_NE(std::string(e.what()).find("HOST:PORT"), std::string::npos) << bad << ": " << e.what();
    }
    EXPECT_EQ(s.snapshot()->backend, "sim") << bad;
  }
  EXPECT_THROW(s.setBackend("rig", {{"address", 7650}}), InputError);
  EXPECT_THROW(s.setBackend("rig", {{"reply_timeout_ms", 0}}), InputError);
  EXPECT_THROW(s.setBackend("rig", {{"colour", "red"}}), InputError);
  EXPECT_NO_THROW(s.setBackend("rig", {{"address", "localhost:7650"}}));
  EXPECT_NO_THROW(s.setBackend("rig", {{"address", "rig-1.lab_net:7650"}}));
  expectUsable(s);
}

// A World that cannot be made fails the step while the C-space is being built (status
// "building"): the session must not stay there (it did, and every later command answered 409).
TEST(SessionFailures, AWorldThatCannotBeMadeLeavesNoWorkingStatus) {
  Session::registerBackend("broken-test-rig", [](const WorldContext&) -> std::shared_ptr<World> {
    throw InputError("", "/options/address", "rig address expects HOST:PORT, got 'nonsense'");
  });
  Session s;
  s.loadScene("peg-in-hole");
  quick(s);
  s.setBackend("broken-test-rig", {{"address", "nonsense"}});
  try {
    s.step();
    ADD_FAILURE() << "the step ran";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("HOST:PORT"), std::string::npos) << e.what();
  }
  EXPECT_EQ(s.snapshot()->status, SessionStatus::Error);
  EXPECT_NE(s.snapshot()->message.find("HOST:PORT"), std::string::npos) << s.snapshot()->message;
  // the same through the asynchronous path (the browser's Step)
  s.postStep();
  EXPECT_EQ(waitSettled(s), SessionStatus::Error);
  s.postRun();
  EXPECT_EQ(waitSettled(s), SessionStatus::Error);
  expectUsable(s);
}

TEST(SessionFailures, AnUnreachableRigFailsTheRunWithTheReason) {
  Session s;
  s.loadScene("open-table");
  quick(s);
  s.setParam("max_steps", 5);
  s.setBackend("rig", {{"address", "127.0.0.1:1"}, {"connect_timeout_ms", 200}});
  RunMetrics m = s.run();
  EXPECT_FALSE(m.success);
  EXPECT_NE(m.failure.find("world fault: rig link down"), std::string::npos) << m.failure;
  EXPECT_NE(m.failure.find("cannot connect to 127.0.0.1:1"), std::string::npos) << m.failure;
  EXPECT_NE(m.failure.find("no push is sent"), std::string::npos) << m.failure;
  EXPECT_EQ(s.snapshot()->status, SessionStatus::Failed);
  expectUsable(s);
}

TEST(SessionFailures, ARejectedParameterChangesNothing) {
  Session s;
  s.loadScene("peg-in-hole");
  quick(s);
  const auto before = s.snapshot()->params;
  EXPECT_THROW(s.setParam("k", 0), InputError);
  EXPECT_THROW(s.setParams({{"l", 3}, {"k", "four"}}), InputError);
  EXPECT_THROW(s.setParam("no_such_param", 1), InputError);
  EXPECT_EQ(s.snapshot()->params, before);
  EXPECT_EQ(s.snapshot()->status, SessionStatus::Idle);
  expectUsable(s);
}

TEST(SessionFailures, APlanWithNoPathLeavesTheSessionUsable) {
  Session s;
  s.loadScene("peg-in-hole");
  quick(s);
  Obstacle wall;
  wall.id = "cut";
  wall.wall = Wall{{0.0, 0.25}, {0.4572, 0.25}, 0.02};  // from border to border, between start and goal
  wall.polygon.outer = wallRectangle(wall.wall->from, wall.wall->to, wall.wall->thickness);
  s.addObstacle(wall);
  PlannedPath p = s.plan();
  EXPECT_FALSE(p.found);
  EXPECT_FALSE(p.reason.empty());
  EXPECT_EQ(s.snapshot()->status, SessionStatus::Idle);
  RunMetrics m = s.run();
  EXPECT_FALSE(m.success);
  EXPECT_FALSE(m.failure.empty());
  EXPECT_FALSE(working(s.snapshot()->status)) << s.snapshot()->status;
  EXPECT_NO_THROW(s.cancel());
  EXPECT_NO_THROW(s.reset());
  EXPECT_NO_THROW(s.setBackend("sim"));
  s.removeObstacle("cut");
  EXPECT_TRUE(s.plan().found);
  expectUsable(s);
}
