// Ambiguous contexts (§1.2.4) and the knowledge set (eq. 6.7): core/exec/context_choice.h and the
// engine's use of them.
#include "core/exec/engine.h"

#include <gtest/gtest.h>

using namespace lcnp;

namespace {
Polygon square() {
  Polygon p;
  p.outer = {{-0.02, -0.02}, {0.02, -0.02}, {0.02, 0.02}, {-0.02, 0.02}};
  return p;
}
const double kStandoff = ActionSetParams{}.standoff;
// The object follows the in-contact part of the push by 80 % (no turn): a stand-in simulator.
PushResult slidePush(const Pose2& pose, const PushAction& a) {
  PushResult r;
  r.before = pose;
  r.contact = true;
  const double travel = std::max(0.0, norm(a.delta) - kStandoff);
  const Vec2 u = normalized(a.delta);
  r.after = {pose.x + 0.8 * travel * u.x, pose.y + 0.8 * travel * u.y, pose.theta};
  r.pusher_travel = travel;
  return r;
}
// 64 × 64 × 36 cells over 0.6 m; rows j ≤ 12 occupied in every slice (a wall along y ≈ 0.12).
std::shared_ptr<OccupancyGrid> bandGrid() {
  auto g = std::make_shared<OccupancyGrid>(GridSpec{64, 64, 36, {0, 0, 0.6, 0.6}});
  for (int k = 0; k < 36; ++k)
    for (int j = 0; j <= 12; ++j)
      for (int i = 0; i < 64; ++i) g->set({i, j, k}, true);
  return g;
}

RunMetrics runAlongWall(ContextChoice choice, Estimator est, uint64_t seed, std::vector<LogRecord>* log = nullptr) {
  auto grid = bandGrid();
  auto lib = std::make_shared<ControllerLibrary>(square(), ControllerParams{}, slidePush, slidePush);
  Task t;
  t.id = "t";
  t.start = {0.1, 0.14, 0};
  t.goal = {0.45, 0.14, 0};
  t.tolerance = {0.01, degToRad(10)};
  SimWorldConfig wc;
  wc.seed = seed;
  wc.errors.position = 0.01;
  wc.errors.theta = degToRad(5);
  wc.errors.push_direction = degToRad(5);
  auto world = std::make_shared<SimWorld>(slidePush, t.start, wc);
  EngineParams p;
  p.prebuild_contexts = false;
  p.contexts = choice;
  p.estimator = est;
  p.sensing = wc.errors;
  p.choice_seed = seed;
  Engine e(grid, lib, world, t, p);
  RunMetrics m = e.run();
  if (log) *log = e.log();
  return m;
}
} // namespace

TEST(PossibleContexts, OneContextFarFromWallsSeveralNearThem) {
  auto g = bandGrid();
  // Cell (i, 13) is the first free row: its −y neighbour is the wall (context bit 3).
  StateRegion far{{0.3, 0.4, 0}, 0.01, 0.01, degToRad(5), true};
  PossibleContexts a = possibleContexts(*g, far);
  ASSERT_EQ(a.contexts.size(), 1u);
  EXPECT_EQ(a.contexts[0], 0);
  EXPECT_FALSE(a.ambiguous());
  // Row 13 (y in [0.1219, 0.1313]) touches the wall; a 1 cm ball about y = 0.14 meets it and row 14.
  StateRegion near{{0.3, 0.14, 0}, 0.01, 0.01, degToRad(5), true};
  PossibleContexts b = possibleContexts(*g, near);
  EXPECT_TRUE(b.ambiguous());
  EXPECT_NE(std::find(b.contexts.begin(), b.contexts.end(), uint8_t(kMinusY)), b.contexts.end());
  EXPECT_NE(std::find(b.contexts.begin(), b.contexts.end(), uint8_t(0)), b.contexts.end());
  for (size_t n = 0; n < b.contexts.size(); ++n) EXPECT_EQ(g->context(b.cells[n]), b.contexts[n]);
}

TEST(PossibleContexts, TheDiscLeavesOutTheBoxCorners) {
  auto g = std::make_shared<OccupancyGrid>(GridSpec{20, 20, 4, {0, 0, 2, 2}});
  for (int k = 0; k < 4; ++k) g->set({10, 10, k}, true);  // one occupied column; its neighbours are contacts
  // About (1.4, 1.4) ± 0.32 the box reaches cells (11, 10) and (10, 11) beside the occupied one, but
  // their nearest points (1.2, 1.1) and (1.1, 1.2) are 0.36 away: outside the disc.
  StateRegion box{{1.4, 1.4, 0}, 0.32, 0.32, 0, false};
  StateRegion disc = box;
  disc.disc = true;
  EXPECT_TRUE(possibleContexts(*g, box).ambiguous());
  EXPECT_FALSE(possibleContexts(*g, disc).ambiguous());
}

TEST(KnowledgeSet, IntersectsReadingsAndResetsOnAContradiction) {
  ErrorModel err;
  err.position = 0.01;
  err.theta = degToRad(10);
  err.push_direction = 0;
  KnowledgeSet k;
  k.reset({0.5, 0.5, 0.1}, err);
  EXPECT_DOUBLE_EQ(k.region().hx, 0.01);
  // A second reading 1.2 cm to the right: the two boxes overlap in [0.502, 0.51].
  EXPECT_TRUE(k.update({0.512, 0.5, 0.1}, err));
  EXPECT_NEAR(k.region().hx, 0.004, 1e-12);
  EXPECT_NEAR(k.estimate().x, 0.506, 1e-12);
  EXPECT_NEAR(k.region().hy, 0.01, 1e-12);
  // The forward projection moves the set with the predicted motion and grows it.
  k.project({0.02, 0, 0}, err, 0.5);
  EXPECT_NEAR(k.estimate().x, 0.526, 1e-12);
  EXPECT_NEAR(k.region().hx, 0.014, 1e-12);
  // A reading the set cannot explain: reset to the reading's box, counted.
  EXPECT_FALSE(k.update({0.2, 0.2, 0.1}, err));
  EXPECT_EQ(k.resets(), 1);
  EXPECT_DOUBLE_EQ(k.estimate().x, 0.2);
  // θ across the wrap: 359° and 3° readings intersect near 1°.
  KnowledgeSet w;
  w.reset({0.5, 0.5, degToRad(359)}, err);
  EXPECT_TRUE(w.update({0.5, 0.5, degToRad(3)}, err));
  EXPECT_NEAR(radToDeg(wrapPi(w.estimate().theta)), 1.0, 1e-9);
}

TEST(EngineAmbiguity, NearestCountsAmbiguityWithoutChangingTheChoice) {
  std::vector<LogRecord> log;
  RunMetrics m = runAlongWall(ContextChoice::Nearest, Estimator::Plain, 3, &log);
  EXPECT_GT(m.ambiguous_cycles, 0);  // the path runs 2 cm from the wall with a 1 cm sensing ball
  EXPECT_EQ(m.random_context_changes, 0);
  int ambiguous = 0;
  for (const LogRecord& r : log) ambiguous += r.possible_contexts > 1;
  EXPECT_EQ(ambiguous, m.ambiguous_cycles);
  EXPECT_GT(toJson(m).at("ambiguous_cycles").get<int>(), 0);
}

TEST(EngineAmbiguity, RandomChoosesAmongThePossibleContexts) {
  std::vector<LogRecord> log;
  RunMetrics m = runAlongWall(ContextChoice::Random, Estimator::Plain, 3, &log);
  EXPECT_GT(m.ambiguous_cycles, 0);
  EXPECT_GT(m.random_context_changes, 0);
  EXPECT_LE(m.random_context_changes, m.ambiguous_cycles);
  // The same seed gives the same run (the choice has its own seeded generator).
  RunMetrics again = runAlongWall(ContextChoice::Random, Estimator::Plain, 3);
  EXPECT_EQ(again.steps, m.steps);
  EXPECT_EQ(again.random_context_changes, m.random_context_changes);
}

TEST(EngineKnowledgeSet, TheSetsCentreIsANearerEstimateThanTheReading) {
  double plain = 0, known = 0;
  int resets = 0, runs = 0;
  for (uint64_t seed = 1; seed <= 4; ++seed) {
    RunMetrics a = runAlongWall(ContextChoice::Nearest, Estimator::Plain, seed);
    RunMetrics b = runAlongWall(ContextChoice::Nearest, Estimator::KnowledgeSet, seed);
    plain += a.meanEstimateError();
    known += b.meanEstimateError();
    resets += b.knowledge_resets;
    runs += b.success;
  }
  EXPECT_LT(known, plain);
  EXPECT_GE(runs, 3);
  EXPECT_EQ(resets, 0);  // the models here are the world's own: no reading contradicts the set
}
