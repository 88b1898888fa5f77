// Fig. 4-14: the free-space controller moves the L-shape from (40, 40, 0.8) and (40, 40, 1.57) to
// (0, 0, 0). Units: centimetres for x, y and radians for θ, as in the thesis; the table is 1.2 m
// square with no walls, centred so that (0, 0) lies inside. Real simulator, thesis error models.
#include "core/exec/engine.h"
#include "core/scene/scene_io.h"

#include <gtest/gtest.h>

#include <cstdio>

using namespace lcnp;

namespace {
RunMetrics freeSpaceRun(const Pose2& start, uint64_t seed) {
  Polygon L = loadShape("l-shape");
  PushEnvironment env;
  env.object = L;
  env.workspace = {-0.6, -0.6, 0.6, 0.6};
  PushParams pp;
  pp.step = 0.001;  // coarser integration keeps the scenario quick
  auto grid = std::make_shared<OccupancyGrid>(GridSpec{64, 64, 36, env.workspace});
  auto lib = std::make_shared<ControllerLibrary>(L, ControllerParams{}, makePushSimulator(env, pp, seed), makePushSimulator(env, pp, seed));
  Task t;
  t.start = start;
  t.goal = {0, 0, 0};
  t.tolerance = {0.01, degToRad(10)};
  SimWorldConfig wc;
  wc.seed = seed;
  auto world = std::make_shared<SimWorld>(makePushSimulator(env, pp, seed + 1000), start, wc);
  EngineParams ep;
  ep.free_space_only = true;
  Engine e(grid, lib, world, t, ep);
  return e.run();
}
} // namespace

TEST(FreeSpaceScenario, LShapeFromFig4_14Starts) {
  for (Pose2 s : {Pose2{0.40, 0.40, 0.8}, Pose2{0.40, 0.40, 1.57}}) {
    RunMetrics m = freeSpaceRun(s, 1);
    std::printf("[Fig. 4-14] from (40 cm, 40 cm, %.2f rad): success %d, %d pushes, %.2f m pusher travel, error %.1f mm "
                "%.1f deg, %.0f ms %s\n",
                s.theta, m.success, m.steps, m.pusher_distance, 1000 * m.final_position_error,
                radToDeg(m.final_theta_error), m.wall_ms, m.failure.c_str());
    EXPECT_TRUE(m.success) << m.failure;
    EXPECT_EQ(m.contexts_seen, (std::vector<uint8_t>{0}));  // the free-space controller alone
    // The straight-line distance is 0.57 m: the pusher travels more, but not wildly more.
    EXPECT_LT(m.pusher_distance, 6.0);
  }
}
