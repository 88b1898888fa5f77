// The chapter-1 point robot (§1.2, Figs. 1-14, 1-15, 1-17): core/point/point_domain.h.
#include "core/point/point_domain.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

using namespace lcnp;

TEST(PointScene, FloorHoleAndContexts) {
  PointScene s;
  EXPECT_TRUE(s.blocked({-1, 0}));
  EXPECT_FALSE(s.blocked({0, 0}));                 // the hole's top
  EXPECT_FALSE(s.blocked({0, 1 - s.hole_depth}));  // its bottom
  EXPECT_TRUE(s.blocked({0, -s.hole_depth}));
  EXPECT_TRUE(s.inGoal(s.goal()));
  EXPECT_EQ(pointContext(s, {5, 5}), 0);
  EXPECT_EQ(pointContext(s, {5, 1}), kPointMinusY);                    // on the floor (Fig. 1-13b)
  EXPECT_EQ(pointContext(s, {0, -1}), kPointPlusX | kPointMinusX);     // in the hole
  EXPECT_EQ(pointContext(s, s.goal()), kPointPlusX | kPointMinusX | kPointMinusY);
  // The local model at the floor beside the hole offers the floor, free space above the hole and more.
  const std::vector<uint8_t> l = localContexts(s, {1, 1});
  EXPECT_EQ(l.front(), kPointMinusY);
  EXPECT_GE(l.size(), 3u);
}

TEST(PointControllers, ControlMap0AndControlMapBAsInTheThesis) {
  EXPECT_EQ(controlMap0(1, 0), 0);
  EXPECT_EQ(controlMap0(0, 1), 2);
  EXPECT_EQ(controlMap0(-1, 0), 4);
  EXPECT_EQ(controlMap0(0, -1), 6);
  EXPECT_EQ(controlMap0(1, -1), 7);   // a_7 of the operator plan K = (a_7, …, a_6, …)
  EXPECT_EQ(controlMap0(1, -0.3), 0); // within 22.5° of +x
  EXPECT_EQ(controlMap0(0, 0), -1);
  // ControlMapB (Fig. 1-15): an error into the floor becomes a move along it.
  EXPECT_EQ(controlMapFor(kPointMinusY, 0.5, -4), 0);
  EXPECT_EQ(controlMapFor(kPointMinusY, -0.5, -4), 4);
  EXPECT_EQ(controlMapFor(kPointMinusY, 1, 3), controlMap0(1, 3));  // away from the floor: ControlMap0
  // In the hole the side walls leave only the way down.
  EXPECT_EQ(controlMapFor(kPointPlusX | kPointMinusX, 6, -3), 6);
  EXPECT_EQ(controlMapFor(kPointPlusX | kPointMinusX | kPointMinusY, 6, -3), -1);
}

TEST(PointRun, WithoutErrorsBothMethodsReachTheHole) {
  PointScene s;
  s.start_radius = 0;
  PointRunOptions o;
  o.errors = {0, false, 0};
  o.eps_x = 0.4;  // the first waypoint exactly: with ±1 the plain map may turn down one column early and stop there
  for (PointMethod m : {PointMethod::Lcnp, PointMethod::PlainMap}) {
    o.method = m;
    PointRun r = runPoint(s, o);
    EXPECT_TRUE(r.success) << pointMethodName(m) << ": " << r.failure;
    EXPECT_TRUE(s.inGoal(r.trail.back()));
    EXPECT_LT(r.steps, 40);
  }
}

TEST(PointRun, Fig1_17LocalControlSucceedsWhereThePlainMapFails) {
  PointScene s;
  PointRunOptions o;  // position error 8 × the hole width, random context error, 10 % control error
  o.method = PointMethod::Lcnp;
  PointSummary lcnp = summarizePointRuns(runPointSeeds(s, o, 200));
  o.method = PointMethod::PlainMap;
  PointSummary plain = summarizePointRuns(runPointSeeds(s, o, 200));
  std::printf("LCNP %d/%d (%.1f steps), plain map %d/%d (%.1f steps)\n", lcnp.successes, lcnp.runs, lcnp.mean_steps,
              plain.successes, plain.runs, plain.mean_steps);
  // Within 60 actions (2.5 × the errorless path): measured 0.83 against 0.43.
  EXPECT_GE(lcnp.successRate(), 0.75);
  EXPECT_LE(plain.successRate(), lcnp.successRate() - 0.25);
  EXPECT_LT(lcnp.median_steps_success, plain.median_steps_success);
}

TEST(PointRun, ThePlainMapStopsOnTheFloorBesideTheHole) {
  // Turned down one column beside the hole (the waypoint's ±1 tolerance), ControlMap0 pushes straight
  // into the floor for ever; ControlMapB slides along it into the hole.
  PointScene s;
  s.start = {-1, 1};
  s.start_radius = 0;
  PointRunOptions o;
  o.errors = {0, false, 0};
  o.method = PointMethod::PlainMap;
  PointRun plain = runPoint(s, o);
  EXPECT_FALSE(plain.success);
  EXPECT_EQ(plain.blocked_moves, o.max_steps);
  o.method = PointMethod::Lcnp;
  PointRun lcnp = runPoint(s, o);
  EXPECT_TRUE(lcnp.success) << lcnp.failure;
  EXPECT_EQ(lcnp.blocked_moves, 0);
}

TEST(PointRun, SameSeedSameRun) {
  PointScene s;
  PointRunOptions o;
  o.seed = 7;
  PointRun a = runPoint(s, o), b = runPoint(s, o);
  EXPECT_EQ(a.steps, b.steps);
  ASSERT_EQ(a.trail.size(), b.trail.size());
  for (size_t i = 0; i < a.trail.size(); ++i) EXPECT_EQ(a.trail[i], b.trail[i]);
}

// §1.2.3, Figs. 1-8 and 1-9: the behaviours' outputs from the Blocked predicate, and MoveUpAndRight's
// inhibition of MoveRight with its mono-stable (a_2 twice, then a_0) holding the actuator.
TEST(PointBehaviours, OutputsAndInhibitionAsInFigs1_8And1_9) {
  int mono = 0;
  EXPECT_EQ(pointBehaviours(0, true, mono), 6) << "MoveDown in free space";
  EXPECT_EQ(pointBehaviours(kPointMinusY, true, mono), 0) << "MoveRight on the floor";
  EXPECT_EQ(mono, 0);
  // Blocked below and to the right: MoveRight (a_0) and MoveUpAndRight both active; the latter wins.
  EXPECT_EQ(pointBehaviours(kPointMinusY | kPointPlusX, true, mono), 2);
  EXPECT_EQ(pointBehaviours(0, true, mono), 2) << "the mono-stable holds: MoveDown inhibited";
  EXPECT_EQ(pointBehaviours(0, true, mono), 0) << "then Output(a_0)";
  EXPECT_EQ(mono, 0);
  EXPECT_EQ(pointBehaviours(0, true, mono), 6) << "idle again";
  // Without MoveUpAndRight (Fig. 1-8 alone) the same reading gives MoveRight's a_0.
  EXPECT_EQ(pointBehaviours(kPointMinusY | kPointPlusX, false, mono), 0);
  EXPECT_EQ(mono, 0);
}

TEST(PointScene, Fig1_4bStepIsBlockedAndDrawn) {
  const PointScene s = fig14bScene();
  ASSERT_GT(s.step_height, 0);
  EXPECT_TRUE(s.blocked({s.step_x, s.step_height}));
  EXPECT_FALSE(s.blocked({s.step_x, s.step_height + 1}));
  EXPECT_EQ(pointContext(s, {s.step_x - 1, 1}), kPointMinusY | kPointPlusX);  // at the step's foot
  EXPECT_LT(s.step_x + s.step_width, 0) << "left of the hole";
  EXPECT_LT(s.start.x + s.start_radius, s.step_x) << "right of every start";
  // The outline climbs the step: some vertex at the step's top.
  bool top = false;
  for (const auto& v : s.outline()) top = top || v[1] == s.step_height + 0.5;
  EXPECT_TRUE(top);
  EXPECT_EQ(fig13Scene().outline().size(), 8u) << "Fig. 1-3: the floor with the hole";
  EXPECT_THROW(pointSceneNamed("fig1-9"), std::exception);
}

// §1.2.3: "If we simulate these behaviors on the given starting configuration, we can see that they do
// accomplish the given task"; Fig. 1-4b "poses more of a problem", solved by adding MoveUpAndRight.
// Blocked is exact here, as in §1.2.3's illustration ("we have finessed the issue of what Sensed
// returns"); the control error is the thesis's 10 %.
TEST(PointBehaviours, Fig1_4bDefeatsMoveDownRightAndMoveUpAndRightFixesIt) {
  PointRunOptions opt;
  opt.errors.context_error = false;
  opt.method = PointMethod::MoveDownRight;
  const PointSummary two_flat = summarizePointRuns(runPointSeeds(fig13Scene(), opt, 100));
  const PointSummary two_step = summarizePointRuns(runPointSeeds(fig14bScene(), opt, 100));
  opt.method = PointMethod::Behaviours;
  const std::vector<PointRun> three = runPointSeeds(fig14bScene(), opt, 100);
  const PointSummary three_step = summarizePointRuns(three);
  EXPECT_GE(two_flat.successRate(), 0.95) << "Fig. 1-3: MoveDown and MoveRight accomplish the task";
  EXPECT_EQ(two_step.successes, 0) << "Fig. 1-4b: stuck at the step's foot";
  EXPECT_GE(three_step.successRate(), 0.95) << "MoveUpAndRight climbs it";
  for (const PointRun& r : three)
    if (r.success) {
      EXPECT_GE(r.up_and_right, 1);
      const bool on_step = std::any_of(r.trail.begin(), r.trail.end(), [](LatticePoint p) {
        const PointScene s = fig14bScene();
        return p.x >= s.step_x && p.x < s.step_x + s.step_width && p.y == s.step_height + 1;
      });
      EXPECT_TRUE(on_step) << "a successful run crossed the step's top";
    }
  // With Fig. 1-17's random context error the one-column hole is missed: Blocked(py − 1) read above it
  // sends MoveRight past it, and nothing brings the robot back ("If the starting configuration is to
  // the right hand side of this hole, these two behaviors will not suffice").
  PointRunOptions noisy;
  noisy.method = PointMethod::MoveDownRight;
  noisy.max_steps = 200;
  const std::vector<PointRun> nr = runPointSeeds(fig13Scene(), noisy, 200);
  int failed = 0, right_of_hole = 0;
  for (const PointRun& r : nr)
    if (!r.success) ++failed, right_of_hole += r.trail.back().x >= fig13Scene().hole_width;
  EXPECT_GT(failed, 10) << "the context error defeats the behaviours on some seeds";
  EXPECT_EQ(right_of_hole, failed) << "every failure ends past the hole";
  // Without errors, deterministically.
  PointRunOptions exact;
  exact.errors = {0, false, 0};
  exact.method = PointMethod::MoveDownRight;
  const PointRun stuck = runPoint(fig14bScene(), exact);
  EXPECT_FALSE(stuck.success);
  EXPECT_EQ(stuck.trail.back().x, fig14bScene().step_x - 1) << "at the foot of the step";
  exact.method = PointMethod::Behaviours;
  EXPECT_TRUE(runPoint(fig14bScene(), exact).success);
}
