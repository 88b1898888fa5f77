// simulatePush among obstacles: the collide engineer's continuous collision test and contact response
// (sequential and penalty) inside the push integrator. The pushed object never ends inside an obstacle.
#include "core/push/collide.h"
#include "core/push/push.h"
#include "tests/push/random_cases.h"

#include <gtest/gtest.h>

using namespace lcnp;

namespace {

Obstacle wallAt(const std::string& id, Vec2 from, Vec2 to, double thickness = 0.0254) {
  Obstacle o;
  o.id = id;
  o.wall = Wall{from, to, thickness};
  o.polygon.outer = wallRectangle(from, to, thickness);
  return o;
}

PushEnvironment squareBelowWall() {
  PushEnvironment env;
  env.object.outer = {{-0.03, -0.03}, {0.03, -0.03}, {0.03, 0.03}, {-0.03, 0.03}};
  // The wall's lower face at y = 0.24: the square (top at 0.23 when centred at 0.2) has 1 cm to go.
  env.obstacles.push_back(wallAt("wall", {0.0, 0.24 + 0.0127}, {0.4, 0.24 + 0.0127}));
  return env;
}

} // namespace

TEST(PushObstacles, HeadOnIntoAWallStopsAtItWithoutPenetrating) {
  const PushEnvironment env = squareBelowWall();
  for (ContactResponse resp : {ContactResponse::Sequential, ContactResponse::Penalty}) {
    PushParams p;
    p.response = resp;
    std::mt19937_64 rng(1);
    const PushResult r = simulatePush(env, {0.2, 0.2, 0.0}, {{0.2, 0.16}, {0.0, 0.06}}, p, rng);
    EXPECT_TRUE(r.contact);
    EXPECT_FALSE(penetrates(env.object, r.after, env.obstacles, 1e-7));
    EXPECT_NEAR(r.after.y, 0.21, 2e-4);  // stopped against the wall
    EXPECT_NEAR(r.after.theta, 0.0, 1e-3);
    ASSERT_FALSE(r.collisions.empty());
    EXPECT_EQ(r.collisions[0].obstacle_id, "wall");
    EXPECT_NEAR(r.collisions[0].point.y, 0.24, 1e-4);
    EXPECT_TRUE(r.jammed);
    EXPECT_LT(r.pusher_travel, 0.06);
  }
}

TEST(PushObstacles, FreeSpaceResultsAreUnchangedByAFarObstacle) {
  PushEnvironment env = squareBelowWall();
  PushEnvironment far = env;
  far.obstacles[0] = wallAt("far", {0.0, 0.45}, {0.4, 0.45});
  env.obstacles.clear();
  PushParams p;
  std::mt19937_64 r1(1), r2(1);
  const PushAction a{{0.21, 0.16}, {0.005, 0.04}};
  const PushResult x = simulatePush(env, {0.2, 0.2, 0.0}, a, p, r1), y = simulatePush(far, {0.2, 0.2, 0.0}, a, p, r2);
  EXPECT_NEAR(x.after.x, y.after.x, 1e-12);
  EXPECT_NEAR(x.after.y, y.after.y, 1e-12);
  EXPECT_NEAR(x.after.theta, y.after.theta, 1e-12);
  EXPECT_TRUE(y.collisions.empty());
}

TEST(PushObstacles, RandomPushesAmongObstaclesNeverEndInside) {
  PushEnvironment env;
  std::mt19937_64 rng(99);
  env.object.outer = test::randomStarPolygon(rng, true);
  env.obstacles.push_back(wallAt("north", {0.0, 0.29}, {0.4, 0.29}));
  env.obstacles.push_back(wallAt("east", {0.29, 0.0}, {0.29, 0.4}));
  Obstacle block;
  block.id = "block";
  block.polygon.outer = {{0.08, 0.08}, {0.13, 0.08}, {0.13, 0.12}, {0.08, 0.12}};
  env.obstacles.push_back(block);
  std::uniform_real_distribution<double> u01(0, 1);
  int touched = 0;
  for (int k = 0; k < 120; ++k) {
    const Pose2 pose{0.2, 0.2, kTwoPi * u01(rng)};
    if (penetrates(env.object, pose, env.obstacles, 0.0)) continue;
    const PushAction a = test::aimedPush(rng, env.object.outer, pose, 0.0, degToRad(60), 0.06);
    PushParams p;
    p.response = k % 2 ? ContactResponse::Penalty : ContactResponse::Sequential;
    const PushResult r = simulatePush(env, pose, a, p, rng);
    EXPECT_FALSE(penetrates(env.object, r.after, env.obstacles, 1e-7)) << "push " << k;
    touched += !r.collisions.empty();
  }
  EXPECT_GT(touched, 10);
}
