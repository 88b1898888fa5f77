#pragma once
// The cluttered random scenes of test_no_interpenetration, shared with the termination regression
// test so that a failing case can be rebuilt exactly from the same generator and seed.
#include "core/push/push.h"
#include "random_cases.h"
#include "test_collide_util.h"

#include <random>
#include <string>
#include <vector>

namespace lcnp::testing_collide {

// A cluttered table: the four border walls and 10 random polygons (some non-convex), one with a hole.
inline std::vector<Obstacle> clutter(std::mt19937_64& rng) {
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

inline bool overlapsAny(const Polygon& placed, const std::vector<Obstacle>& obs) {
  for (const Obstacle& o : obs)
    if (polygonsOverlap(placed, o.polygon)) return true;
  return false;
}

/// One scene of the random-push property test: its environment, parameters and free start pose,
/// drawn from `rng` in the order the test draws them.
struct ClutterScene {
  PushEnvironment env;
  PushParams params;
  Pose2 start;
};
inline ClutterScene clutterScene(std::mt19937_64& rng, ContactResponse response, double step) {
  std::uniform_real_distribution<double> u01(0, 1);
  ClutterScene sc;
  sc.env.obstacles = clutter(rng);
  Loop outline = test::randomStarPolygon(rng, u01(rng) < 0.5);
  for (Vec2& v : outline) v = 0.6 * v;  // 1–4 cm objects among the clutter
  sc.env.object.outer = outline;
  sc.env.object = centredOnCentroid(sc.env.object);
  sc.params.response = response;
  sc.params.mu_contact = 0.2 + 0.6 * u01(rng);
  sc.params.step = step;
  for (;;) {
    sc.start = {0.03 + 0.4 * u01(rng), 0.03 + 0.4 * u01(rng), kTwoPi * u01(rng)};
    if (!overlapsAny(transformed(sc.env.object, sc.start), sc.env.obstacles)) break;
  }
  return sc;
}
/// The next push of a scene (the test's draw order: the length first, then the aim).
inline PushAction clutterPush(std::mt19937_64& rng, const ClutterScene& sc, const Pose2& pose) {
  std::uniform_real_distribution<double> u01(0, 1);
  const double len = 0.008 + 0.025 * u01(rng);
  return test::aimedPush(rng, sc.env.object.outer, pose, 0.0, degToRad(80), len);
}

} // namespace lcnp::testing_collide
