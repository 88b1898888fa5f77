// The chapter-1 point robot (§1.2, Figs. 1-14, 1-15, 1-17): core/point/point_domain.h.
#include "core/point/point_domain.h"

#include <gtest/gtest.h>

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
