#include "core/control/library.h"

#include <gtest/gtest.h>

#include <random>

using namespace lcnp;

namespace {
// The L-shape of the thesis (6 edges), centred on its area centroid.
Polygon lShape() {
  Polygon p;
  p.outer = {{0, 0}, {0.06, 0}, {0.06, 0.02}, {0.02, 0.02}, {0.02, 0.06}, {0, 0.06}};
  return centredOnCentroid(p);
}
// A crude analytic pusher: the object follows the push by 80 % and turns with the moment arm.
PushResult fakePush(const Pose2& pose, const PushAction& a) {
  PushResult r;
  r.before = pose;
  r.contact = true;
  Vec2 c = a.start + a.delta - Vec2{pose.x, pose.y};
  r.after = {pose.x + 0.8 * a.delta.x, pose.y + 0.8 * a.delta.y, pose.theta + 5.0 * cross(c, a.delta)};
  return r;
}
} // namespace

TEST(ActionSet, LShapeHas120ActionsWithThesisSampling) {
  ActionSetParams p;  // k = 4, l = 5, d = 2 cm, θ_max = 60°
  p.length_levels = 1;  // the thesis's one push length (the app's default has three)
  auto acts = makeActionSet(lShape(), p);
  EXPECT_EQ(acts.size(), 120u);
  Polygon L = lShape();
  for (const PushPrimitive& a : acts) {
    EXPECT_NEAR(norm(a.dir), 1.0, 1e-12);
    EXPECT_DOUBLE_EQ(a.length, 0.02);
    Vec2 e0 = L.outer[a.edge], e1 = L.outer[(a.edge + 1) % L.outer.size()];
    EXPECT_LT(pointSegmentDistance(a.contact, e0, e1), 1e-12);
    // Within θ_max of the inward normal (the left normal of a CCW edge).
    Vec2 inward = normalized(perpLeft(e1 - e0));
    EXPECT_GE(dot(a.dir, inward), std::cos(degToRad(60.0)) - 1e-12);
  }
  p.length_levels = 3;
  EXPECT_EQ(makeActionSet(L, p).size(), 360u);
}

TEST(ActionSet, TableFrameFollowsThePose) {
  PushPrimitive a;
  a.contact = {0.01, 0};
  a.dir = {-1, 0};
  a.length = 0.02;
  Pose2 at{0.2, 0.1, kPi / 2};
  PushAction t = toTableFrame(a, at, 0.005);
  EXPECT_NEAR(t.start.x, 0.2, 1e-12);
  EXPECT_NEAR(t.start.y, 0.1 + 0.015, 1e-12);
  EXPECT_NEAR(t.delta.x, 0, 1e-12);
  EXPECT_NEAR(t.delta.y, -0.025, 1e-12);
}

TEST(ForwardTable, NearestNeighbourInBothMetrics) {
  ForwardTable t(0.05);
  t.add(0, {0.02, 0, 0});
  t.add(1, {0, 0.02, 0});
  t.add(2, {0.004, 0.004, 0.3});
  EXPECT_FALSE(t.usesKdTree());
  EXPECT_EQ(t.nearest({0.03, 0.001, 0}, InversionMetric::Euclidean), 0);
  EXPECT_EQ(t.nearest({0, 0.0, 0.4}, InversionMetric::Euclidean), 2);
  // The metrics disagree here. Entry 0 is off by (−4, 0, 12) mm: euclidean 12.65, split 16.0;
  // entry 2 by (12, −4, −3) mm: euclidean 13.0, split 12.65 + 3 = 15.65.
  Pose2 q{0.016, 0.0, 0.24};
  EXPECT_NEAR(t.distance(q, {0.02, 0, 0}, InversionMetric::Split), 0.004 + 0.012, 1e-12);
  EXPECT_EQ(t.nearest(q, InversionMetric::Euclidean), 0);
  EXPECT_EQ(t.nearest(q, InversionMetric::Split), 2);
}

TEST(ForwardTable, KdTreeAgreesWithLinearScan) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-0.02, 0.02), r(-0.5, 0.5);
  ForwardTable t(0.04, 100);
  for (int i = 0; i < 500; ++i) t.add(i, {u(rng), u(rng), r(rng)});
  t.finalize();
  ASSERT_TRUE(t.usesKdTree());
  // Some usage statistics so the filter removes entries.
  for (int i = 0; i < 500; i += 3) for (int n = 0; n < 4; ++n) t.recordOutcome(i, false);
  SelectionFilter f{3, 0.5};
  for (int q = 0; q < 300; ++q) {
    Pose2 d{2 * u(rng), 2 * u(rng), 2 * r(rng)};
    for (InversionMetric m : {InversionMetric::Euclidean, InversionMetric::Split}) {
      EXPECT_EQ(t.nearest(d, m), t.nearestLinear(d, m)) << metricName(m);
      int a = t.nearest(d, m, f), b = t.nearestLinear(d, m, f);
      EXPECT_EQ(a, b);
      EXPECT_NE(a % 3, 0);  // excluded entries never come back
    }
  }
}

TEST(ForwardTable, NullActionWhenNothingHelps) {
  ForwardTable t(0.05);
  t.add(0, {0.02, 0, 0});
  t.add(1, {0.02, 0.005, 0});
  Selection s = t.select({-0.05, 0, 0}, InversionMetric::Euclidean);
  EXPECT_EQ(s.entry, -1);
  EXPECT_NEAR(s.cost, s.null_cost, 1e-12);
  Selection g = t.select({0.05, 0.004, 0}, InversionMetric::Euclidean);
  EXPECT_EQ(g.entry, 1);
  EXPECT_LT(g.cost, g.null_cost);
  ForwardTable empty(0.05);
  EXPECT_EQ(empty.select({0.05, 0, 0}, InversionMetric::Split).entry, -1);
}

TEST(ForwardTable, StatisticsCountUsesAndSuccesses) {
  ForwardTable t(0.05);
  t.add(4, {0.02, 0, 0});
  t.recordOutcome(0, true);
  t.recordOutcome(0, false);
  t.recordOutcome(0, false);
  EXPECT_EQ(t.entries()[0].uses, 3);
  EXPECT_EQ(t.entries()[0].successes, 1);
  SelectionFilter f{3, 0.5};
  EXPECT_EQ(t.nearest({0.02, 0, 0}, InversionMetric::Euclidean, f), -1);
}

TEST(ControllerLibrary, BuildsOnDemandCachesAndUsesFreeSpaceForContextZero) {
  int withCalls = 0, freeCalls = 0;
  PushSimulator with = [&](const Pose2& p, const PushAction& a) { ++withCalls; return fakePush(p, a); };
  PushSimulator fs = [&](const Pose2& p, const PushAction& a) { ++freeCalls; return fakePush(p, a); };
  ControllerParams thesis;  // one push length: the 120 actions of the thesis's L
  thesis.actions.length_levels = 1;
  ControllerLibrary lib(lShape(), thesis, with, fs);
  bool built = false;
  LocalController& c0 = lib.get(0, {0.2, 0.2, 0}, &built);
  EXPECT_TRUE(built);
  EXPECT_EQ(freeCalls, 120);
  EXPECT_EQ(withCalls, 0);
  EXPECT_EQ(c0.table.size(), 120u);
  EXPECT_TRUE(c0.table.usesKdTree());  // 120 > 100
  lib.get(0, {0.1, 0.1, 1}, &built);
  EXPECT_FALSE(built);
  EXPECT_EQ(freeCalls, 120);
  LocalController& c5 = lib.get(kPlusX | kPlusY, {0.2, 0.2, 0}, &built);
  EXPECT_TRUE(built);
  EXPECT_EQ(withCalls, 120);
  EXPECT_EQ(c5.id, 1);
  EXPECT_EQ(lib.builtCount(), 2u);
  EXPECT_EQ(lib.builtOrder(), (std::vector<uint8_t>{0, 5}));
  // The table is in the object frame: the same push from a turned pose gives the same Δ.
  LocalController again = lib.build(0, {0.3, 0.1, 1.0}, fs);
  for (size_t i = 0; i < again.table.size(); ++i) {
    EXPECT_NEAR(again.table.entries()[i].delta.x, c0.table.entries()[i].delta.x, 1e-9);
    EXPECT_NEAR(again.table.entries()[i].delta.theta, c0.table.entries()[i].delta.theta, 1e-9);
  }
}

TEST(ControllerLibrary, DropsPushesThatMissTheObject) {
  PushSimulator miss = [](const Pose2& p, const PushAction&) { PushResult r; r.before = r.after = p; return r; };
  ControllerLibrary lib(lShape(), ControllerParams{}, miss, miss);
  EXPECT_EQ(lib.get(3, {0.2, 0.2, 0}).table.size(), 0u);
}
