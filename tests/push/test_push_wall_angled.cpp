// Angled pushes into a wall slide the object along it (§5.4, the engine's "slide along a wall"): an
// object resting on a wall, pushed on its side face 20–60° toward the wall, moves along the wall with
// the wall contact acting as a constraint — it must not end `jammed` — for both contact responses.
#include "core/push/collide.h"
#include "core/push/push.h"
#include "test_collide_util.h"

#include <gtest/gtest.h>

using namespace lcnp;
using namespace lcnp::testing_collide;

namespace {

constexpr double kWallTop = 0.1;  // the wall fills y ≤ 0.1

Obstacle wallBelow() {
  Obstacle wall;
  wall.id = "wall";
  wall.wall = Wall{{0.0, kWallTop - 0.0127}, {0.4572, kWallTop - 0.0127}, 0.0254};
  wall.polygon.outer = wallRectangle(wall.wall->from, wall.wall->to, wall.wall->thickness);
  return wall;
}

Polygon rectangle(double w, double h) {
  Polygon p;
  p.outer = boxLoop(0, 0, w, h);
  return centredOnCentroid(p);
}

Polygon lShape() {
  const double in = 0.0254;
  Polygon p;
  p.outer = {{0, 0}, {3 * in, 0}, {3 * in, in}, {in, in}, {in, 3 * in}, {0, 3 * in}};
  return centredOnCentroid(p);
}

struct Tally {
  int pushes = 0, jammed = 0, slid = 0, penetrated = 0;
};

// The object rests on the wall (its lowest point on it); the pusher starts 4 mm off the left face at
// `frac` of the face's height and moves 2.5 cm at `angle` below the wall's direction.
Tally angledPushes(const Polygon& object, ContactResponse response) {
  PushEnvironment env;
  env.object = object;
  env.obstacles = {wallBelow()};
  const Box2 b = bounds(object);
  Tally t;
  for (double mu_c : {0.3, 0.5, 0.8}) {
    for (double angle_deg = 20; angle_deg <= 60.01; angle_deg += 5) {
      for (double frac : {0.7, 0.85, 0.95}) {
        PushParams params;
        params.response = response;
        params.mu_contact = mu_c;
        std::mt19937_64 rng(1);
        const Pose2 pose{0.15, kWallTop - b.ymin, 0};  // resting on the wall
        const double ang = degToRad(angle_deg), travel = 0.025;
        const Vec2 dir = rotate(Vec2{1, 0}, -ang);
        const Vec2 q = transformPoint(pose, Vec2{b.xmin, b.ymin + frac * (b.ymax - b.ymin)});
        const PushAction act{q - 0.004 / std::cos(ang) * dir, (travel + 0.004 / std::cos(ang)) * dir};
        const PushResult r = simulatePush(env, pose, act, params, rng);
        ++t.pushes;
        if (r.jammed) ++t.jammed;
        if (penetrates(env.object, r.after, env.obstacles, 1e-9)) ++t.penetrated;
        // Slid along the wall: it moved on in +x and stayed on the wall (no lift, no sinking).
        const Box2 placed = bounds(transformed(env.object, r.after));
        if (r.contact && r.after.x - pose.x > 0.2 * travel * std::cos(ang) && std::abs(placed.ymin - kWallTop) < 1e-4)
          ++t.slid;
      }
    }
  }
  std::printf("%s: %d pushes, %d jammed, %d slid, %d penetrated\n",
              response == ContactResponse::Sequential ? "sequential" : "penalty", t.pushes, t.jammed, t.slid,
              t.penetrated);
  return t;
}

void expectSlides(const Polygon& object, ContactResponse response) {
  const Tally t = angledPushes(object, response);
  EXPECT_EQ(t.jammed, 0);
  EXPECT_EQ(t.penetrated, 0);
  EXPECT_EQ(t.slid, t.pushes);
}

} // namespace

TEST(WallAngled, RectangleSlidesSequential) { expectSlides(rectangle(0.05, 0.04), ContactResponse::Sequential); }
TEST(WallAngled, RectangleSlidesPenalty) { expectSlides(rectangle(0.05, 0.04), ContactResponse::Penalty); }
TEST(WallAngled, LShapeSlidesSequential) { expectSlides(lShape(), ContactResponse::Sequential); }
TEST(WallAngled, LShapeSlidesPenalty) { expectSlides(lShape(), ContactResponse::Penalty); }
