// Scripted GUI-less scenarios with the real C-space and pushing simulator under the thesis error
// models (±10° push direction, 1 cm position ball, ±10° angle). Success is judged on the true pose.
#include "core/session/session.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

using namespace lcnp;

namespace {
// Scenario settings: the engine's defaults, with a coarser integration step and controllers built
// only when met, to keep each scenario within a few seconds.
void scenario(Session& s, int seed) {
  s.setParams({{"sim_step", 0.001}, {"prebuild_contexts", false}, {"seed", seed}});
}
void report(const char* name, const RunMetrics& m) {
  std::printf("[%s] success %d, %d pushes, %d replans, %zu contexts, %d controllers, error %.1f mm %.1f deg, %.0f ms%s%s\n",
              name, m.success, m.steps, m.replans, m.contexts_seen.size(), m.controllers_built,
              1000 * m.final_position_error, radToDeg(m.final_theta_error), m.wall_ms, m.failure.empty() ? "" : ": ",
              m.failure.c_str());
}
bool sawContextWith(const RunMetrics& m, uint8_t bit) {
  return std::any_of(m.contexts_seen.begin(), m.contexts_seen.end(), [&](uint8_t c) { return (c & bit) != 0; });
}
} // namespace

TEST(Scenario, SlidesThePegAlongAWall) {
  Session s;
  s.loadScene("wall-slide");
  s.selectTask("slide-below");
  scenario(s, 1);
  // The peg (θ = 0) starts and ends in the last free row of cells under the wall: its +y
  // neighbour is the wall's C-obstacle, so the whole path runs in a contact context.
  auto snap = s.snapshot();
  const GridSpec g = gridSpecOf(s.params(), snap->scene->workspace);
  double y = 0.2054;
  s.setStart({0.0762, y, 0});
  s.setGoal({0.2794, y, 0});
  s.buildCSpace();
  auto occ = s.snapshot()->occupancy;
  Cell c = *g.cellOf({0.15, y, 0});
  ASSERT_FALSE(occ->occupied(c));
  ASSERT_TRUE(occ->context(c) & kPlusY) << "the test row should touch the wall's C-obstacle";
  RunMetrics m = s.run();
  report("wall-slide", m);
  EXPECT_TRUE(m.success) << m.failure;
  EXPECT_TRUE(sawContextWith(m, kPlusY));
  EXPECT_GE(m.controllers_built, 2);  // free space and at least one wall context
}

TEST(Scenario, PushesTheLThroughAGap) {
  Session s;
  s.loadScene("gap");
  s.selectTask("l-through-gap");
  scenario(s, 2);
  RunMetrics m = s.run();
  report("gap", m);
  EXPECT_TRUE(m.success) << m.failure;
  EXPECT_LE(m.final_position_error, s.snapshot()->task.tolerance.position);
}

TEST(Scenario, PlanarPegInHole) {
  Session s;
  s.loadScene("peg-in-hole");
  s.selectTask("insert");
  scenario(s, 3);
  RunMetrics cold = s.run();
  report("peg-in-hole cold", cold);
  EXPECT_TRUE(cold.success) << cold.failure;
  // The goal lies in the slot: the last part of the path is in contexts with walls on both sides.
  EXPECT_TRUE(sawContextWith(cold, kPlusX | kMinusX));
  // A second run reuses the learned controllers (Fig. 4-32): it builds few or none.
  s.setParam("seed", 4);
  s.reset();
  RunMetrics warm = s.run();
  report("peg-in-hole warm", warm);
  EXPECT_TRUE(warm.success) << warm.failure;
  EXPECT_LT(warm.controllers_built, std::max(1, cold.controllers_built));
}
