// The hand-coded behaviours of §4.2.2's first approach (core/control/behaviours.h): which behaviour
// the inhibition of §1.2.3 lets drive in constructed situations, and what each one pushes.
#include "core/control/behaviours.h"
#include "core/cspace/grid.h"
#include "core/scene/scene_io.h"

#include <gtest/gtest.h>

using namespace lcnp;

namespace {

// The moment of the push about the object's centre: > 0 turns it counter-clockwise.
double turn(const PushAction& a, const Pose2& at) { return cross(a.start - Vec2{at.x, at.y}, a.delta); }

// A straight nominal path along +x at y = 0.2, the object on it at x = 0.2.
BehaviourInput onPath() {
  BehaviourInput in;
  in.at = {0.2, 0.2, 0.0};
  in.path = {{0.1, 0.2, 0.0}, {0.35, 0.2, 0.0}};
  in.target = in.path.back();
  in.segment = 0;
  in.stray = strayThreshold(0.4572 / 128, 0.4572 / 128, 0.01);
  return in;
}

} // namespace

TEST(Behaviours, StrayThresholdIsHalfACellDiagonalPlusTheSensingRadius) {
  EXPECT_DOUBLE_EQ(strayThreshold(0.003, 0.004, 0.01), 0.0025 + 0.01);
}

TEST(Behaviours, FollowPathTranslatesThroughTheCentreFromTheFarSide) {
  const Polygon L = loadShape("l-shape");
  const BehaviourInput in = onPath();
  const BehaviourChoice c = chooseBehaviour(L, in, {});
  EXPECT_EQ(c.active, Behaviour::FollowPath) << c.why;
  ASSERT_TRUE(c.push.has_value());
  EXPECT_GT(c.push->delta.x, 0.999 * norm(c.push->delta)) << "along +x";
  EXPECT_LT(c.push->start.x, in.at.x) << "from behind";
  EXPECT_NEAR(turn(*c.push, in.at), 0.0, 1e-9) << "the push line passes through the centre";
  BehaviourParams p;
  EXPECT_LE(norm(c.push->delta), p.standoff + p.d + 1e-12);
}

TEST(Behaviours, FollowPathRotatesTheWayWantedWhenTheTurnDominates) {
  for (const char* shape : {"l-shape", "square-2", "rect-1x2"})  // symmetric edges too
    for (double dtheta : {0.8, -0.8}) {
      const Polygon L = loadShape(shape);
      BehaviourInput in = onPath();
      in.target = {0.201, 0.2, dtheta};
      in.path = {{0.2, 0.2, 0.0}, in.target};
      const BehaviourChoice c = chooseBehaviour(L, in, {});
      EXPECT_EQ(c.active, Behaviour::FollowPath);
      ASSERT_TRUE(c.push.has_value()) << shape << ": " << c.why;
      EXPECT_GT(turn(*c.push, in.at) * dtheta, 0) << shape << " turns toward " << dtheta;
    }
}

TEST(Behaviours, ReturnToPathInhibitsFollowPathOnceStrayed) {
  const Polygon L = loadShape("l-shape");
  BehaviourInput in = onPath();
  in.at.y = 0.2 + 1.5 * in.stray;  // off the path, above it
  const BehaviourChoice c = chooseBehaviour(L, in, {});
  EXPECT_EQ(c.active, Behaviour::ReturnToPath) << c.why;
  ASSERT_TRUE(c.push.has_value());
  EXPECT_LT(c.push->delta.y, -0.999 * norm(c.push->delta)) << "straight back down to the path";
  in.at.y = 0.2 + 0.5 * in.stray;  // within the threshold: FollowPath
  EXPECT_EQ(chooseBehaviour(L, in, {}).active, Behaviour::FollowPath);
}

// Constructed blocked situations: the sensed context has a wall on a side the wanted translation
// points into, so SlideAlongContact drives (it inhibits ReturnToPath and FollowPath, §1.2.3).
TEST(Behaviours, SlideAlongContactInhibitsTheOthersWhenBlocked) {
  const Polygon L = loadShape("l-shape");
  // Waypoint up and to the right; a wall on the +x side (context +x): the slide drops +x, keeps +y.
  BehaviourInput in = onPath();
  in.target = {0.3, 0.3, 0.0};
  in.path = {in.at, in.target};
  in.context = kPlusX;
  BehaviourChoice c = chooseBehaviour(L, in, {});
  EXPECT_EQ(c.active, Behaviour::SlideAlongContact) << c.why;
  ASSERT_TRUE(c.push.has_value());
  EXPECT_NEAR(c.push->delta.x, 0.0, 1e-12) << "nothing into the wall";
  EXPECT_GT(c.push->delta.y, 0);
  // Strayed as well: the slide still wins (it inhibits ReturnToPath), along the wall toward the path.
  in.at = {0.2, 0.2 - 0.02, 0.0};
  in.path = {{0.1, 0.2, 0.0}, {0.35, 0.2, 0.0}};
  in.target = in.path.back();
  in.context = kPlusX | kPlusY;  // walls on +x and +y: the way back (+y) and ahead (+x) both blocked
  c = chooseBehaviour(L, in, {});
  EXPECT_EQ(c.active, Behaviour::SlideAlongContact);
  EXPECT_FALSE(c.push.has_value()) << "nothing left along the walls: stuck, not a push into them";
  // The same strayed object with a wall below it (−y): the way back (+y) does not press on it, so
  // the slide is not triggered and ReturnToPath drives.
  in.context = kMinusY;
  EXPECT_EQ(chooseBehaviour(L, in, {}).active, Behaviour::ReturnToPath);
  // A wall beside the path that the motion does not press on: FollowPath.
  in = onPath();
  in.context = kMinusY;
  EXPECT_EQ(chooseBehaviour(L, in, {}).active, Behaviour::FollowPath);
}

TEST(Behaviours, NothingToDoAtTheWaypoint) {
  const Polygon L = loadShape("l-shape");
  BehaviourInput in = onPath();
  in.target = in.at;
  in.path = {in.at, in.at};
  const BehaviourChoice c = chooseBehaviour(L, in, {});
  EXPECT_EQ(c.active, Behaviour::FollowPath);
  EXPECT_FALSE(c.push.has_value());
}
