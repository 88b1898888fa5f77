// simulatePush among clutter: after 10,000 random pushes per contact-response method the object never
// ends a push inside an obstacle, and a global contact graph kept across the pushes stays consistent
// and agrees with the contacts each push reports.
#include "core/push/contact_graph.h"
#include "core/push/push.h"
#include "random_cases.h"
#include "test_collide_util.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <tuple>

using namespace lcnp;
using namespace lcnp::testing_collide;

namespace {

using FeatureSet = std::set<std::tuple<std::string, char, int, int>>;
FeatureSet features(const std::vector<CollisionContact>& cs) {
  FeatureSet s;
  for (const CollisionContact& c : cs) s.insert({c.obstacle_id, c.type, c.vertex, c.edge});
  return s;
}

// A cluttered table: the four border walls and 10 random polygons (some non-convex), one with a hole.
std::vector<Obstacle> clutter(std::mt19937_64& rng) {
  const double W = 0.4572;
  std::vector<Obstacle> obs;
  const Vec2 corners[4] = {{0, 0}, {W, 0}, {W, W}, {0, W}};
  for (int i = 0; i < 4; ++i) {
    Obstacle o;
    o.id = "wall" + std::to_string(i);
    Vec2 a = corners[i], b = corners[(i + 1) % 4];
    Vec2 out = 0.0127 * normalized(Vec2{b.y - a.y, a.x - b.x});  // centre the rectangle just outside
    o.polygon.outer = wallRectangle(a + out, b + out, 0.0254);
    o.wall = Wall{a, b, 0.0254};
    obs.push_back(o);
  }
  std::uniform_real_distribution<double> u(0.04, W - 0.04);
  for (int i = 0; i < 10; ++i) {
    Obstacle o;
    o.id = "ob" + std::to_string(i);
    o.polygon.outer = randomStar(rng, std::uniform_int_distribution<int>(3, 8)(rng), 0.008, 0.03, {u(rng), u(rng)});
    obs.push_back(o);
  }
  Obstacle ring;
  ring.id = "ring";
  Vec2 c{u(rng), u(rng)};
  ring.polygon.outer = boxLoop(c.x - 0.03, c.y - 0.03, c.x + 0.03, c.y + 0.03);
  ring.polygon.holes = {boxLoop(c.x - 0.02, c.y - 0.02, c.x + 0.02, c.y + 0.02)};
  obs.push_back(ring);
  return obs;
}

bool overlapsAny(const Polygon& placed, const std::vector<Obstacle>& obs) {
  for (const Obstacle& o : obs)
    if (polygonsOverlap(placed, o.polygon)) return true;
  return false;
}

void runRandomPushes(ContactResponse response, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0, 1);
  int pushes = 0, withContacts = 0, blockedOrSliding = 0;
  for (int scene = 0; scene < 100; ++scene) {
    PushEnvironment env;
    env.obstacles = clutter(rng);
    Loop outline = test::randomStarPolygon(rng, u01(rng) < 0.5);
    for (Vec2& v : outline) v = 0.6 * v;  // 1–4 cm objects among the clutter
    env.object.outer = outline;
    env.object = centredOnCentroid(env.object);
    PushParams params;
    params.response = response;
    params.mu_contact = 0.2 + 0.6 * u01(rng);
    // Alternate the integration step: the default 0.5 mm and a coarse 2 mm (larger motions per query).
    params.step = scene % 2 == 0 ? 0.0005 : 0.002;
    PreparedObject obj = prepareObject(env.object);
    ObstacleField field = prepareObstacles(env.obstacles);
    // A free start pose.
    Pose2 pose;
    for (int tries = 0;; ++tries) {
      ASSERT_LT(tries, 10000);
      pose = {0.03 + 0.4 * u01(rng), 0.03 + 0.4 * u01(rng), kTwoPi * u01(rng)};
      if (!overlapsAny(transformed(env.object, pose), env.obstacles)) break;
    }
    ContactGraph graph("object");
    for (int k = 0; k < 100; ++k, ++pushes) {
      PushAction act = test::aimedPush(rng, env.object.outer, pose, 0.0, degToRad(80), 0.008 + 0.025 * u01(rng));
      if (std::getenv("TNI_TRACE")) std::fprintf(stderr, "scene %d push %d pose %.17g %.17g %.17g act %.17g %.17g %.17g %.17g step %g\n", scene, k, pose.x, pose.y, pose.theta, act.start.x, act.start.y, act.delta.x, act.delta.y, params.step);
      auto t0 = std::chrono::steady_clock::now();
      PushResult r = simulatePush(env, pose, act, params, rng);
      double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      if (ms > 20) std::fprintf(stderr, "SLOW scene %d push %d: %.1f ms step %g travel %g jammed %d\n", scene, k, ms, params.step, r.pusher_travel, (int)r.jammed);
      ASSERT_FALSE(penetrates(obj, r.after, field, 1e-9))
          << "scene " << scene << " push " << k << " at (" << r.after.x << ", " << r.after.y << ", "
          << r.after.theta << ")";
      graph.update(obj, r.after, field, 1e-6);
      ASSERT_TRUE(graph.consistent()) << "scene " << scene << " push " << k;
      ASSERT_EQ(features(graph.collisionContacts()), features(r.collisions)) << "scene " << scene << " push " << k;
      if (!r.collisions.empty()) ++withContacts;
      if (r.jammed) ++blockedOrSliding;
      pose = r.after;
    }
  }
  EXPECT_EQ(pushes, 10000);
  // The clutter must actually be hit often, or the test proves nothing.
  EXPECT_GT(withContacts, 500);
  std::printf("%s: %d pushes, %d end in contact, %d jammed\n",
              response == ContactResponse::Sequential ? "sequential" : "penalty", pushes, withContacts,
              blockedOrSliding);
}

} // namespace

TEST(NoInterpenetration, TenThousandRandomPushesSequential) { runRandomPushes(ContactResponse::Sequential, 11); }

TEST(NoInterpenetration, TenThousandRandomPushesPenalty) { runRandomPushes(ContactResponse::Penalty, 12); }
