// The geometric rule of Fig. 4-11 (core/control/geometric_rule.h): it pushes along the wanted
// translation from the far side of the object, turns the way wanted by Mason's rule, and does
// nothing once the wanted motion is below a millimetre and a degree.
#include "core/control/geometric_rule.h"
#include "core/scene/scene_io.h"

#include <gtest/gtest.h>

using namespace lcnp;

namespace {
// The moment of the push about the object's centre: > 0 turns it counter-clockwise.
double turn(const PushAction& a, const Pose2& at) { return cross(a.start - Vec2{at.x, at.y}, a.delta); }
} // namespace

TEST(GeometricRule, PushesAlongTheTranslationFromTheFarSide) {
  const Polygon L = loadShape("l-shape");
  const Pose2 at{0.2, 0.2, 0.3};
  GeometricRuleParams p;
  auto a = geometricRulePush(L, at, {0.3, 0.2, 0.3}, p);
  ASSERT_TRUE(a.has_value());
  EXPECT_GT(a->delta.x, 0.9 * norm(a->delta)) << "along +x";
  EXPECT_LT(a->start.x, at.x) << "from behind the object";
  EXPECT_LE(norm(a->delta), p.standoff + p.d + 1e-12);
}

TEST(GeometricRule, TurnsTheWayWantedAndStopsAtTheTarget) {
  const Polygon L = loadShape("l-shape");
  const Pose2 at{0.2, 0.2, 0.0};
  for (double dtheta : {0.6, -0.6}) {
    auto a = geometricRulePush(L, at, {0.2, 0.2, dtheta}, {});
    ASSERT_TRUE(a.has_value()) << dtheta;
    EXPECT_GT(turn(*a, at) * dtheta, 0) << "Mason's rule: the push's moment has the wanted sign, dtheta " << dtheta;
  }
  EXPECT_FALSE(geometricRulePush(L, at, {0.2005, 0.2, 0.01}, {}).has_value());
}
