// Screw motions (§4.2.3, eq. 4.16): round trips and the arcs points travel on.
#include "core/push/screw.h"
#include "test_collide_util.h"

#include <gtest/gtest.h>

#include <random>

using namespace lcnp;

TEST(CollideScrew, BetweenThenApplyReachesTheTargetPose) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 2000; ++i) {
    Pose2 a{0.3 * u(rng), 0.3 * u(rng), 3 * u(rng)};
    double scale = std::pow(10.0, -6 * std::fabs(u(rng)));  // from 1 m down to micrometres
    Pose2 b{a.x + scale * u(rng), a.y + scale * u(rng), a.theta + (i % 7 == 0 ? 0.0 : 2 * scale * u(rng))};
    ScrewMotion m = screwBetween(a, b);
    Pose2 r = applyScrew(a, m, 1.0);
    EXPECT_NEAR(r.x, b.x, 1e-12 + 1e-12 * scale) << i;
    EXPECT_NEAR(r.y, b.y, 1e-12 + 1e-12 * scale) << i;
    EXPECT_NEAR(r.theta, b.theta, 1e-15) << i;
    Pose2 s = applyScrew(a, m, 0.0);
    EXPECT_DOUBLE_EQ(s.x, a.x);
    EXPECT_DOUBLE_EQ(s.theta, a.theta);
  }
}

TEST(CollideScrew, IcrMatchesEquation416) {
  // A quarter turn about (1, 0) from the origin: the ICR is (1, 0) and dθ = π/2.
  Pose2 a{0, 0, 0}, b{1, -1, kPi / 2};
  ScrewMotion m = screwBetween(a, b);
  ASSERT_FALSE(m.translation);
  EXPECT_NEAR(m.centre.x, 1.0, 1e-12);
  EXPECT_NEAR(m.centre.y, 0.0, 1e-12);
  EXPECT_NEAR(m.dtheta, kPi / 2, 1e-15);
  // No rotation: a translation.
  ScrewMotion t = screwBetween(a, Pose2{0.2, -0.1, 0});
  EXPECT_TRUE(t.translation);
  EXPECT_NEAR(t.shift.x, 0.2, 1e-15);
  EXPECT_NEAR(t.shift.y, -0.1, 1e-15);
}

TEST(CollideScrew, PointsTravelOnArcsAboutTheCentre) {
  ScrewMotion m = screwAbout(Vec2{0.1, 0.2}, 1.3);
  Vec2 p{0.4, -0.1};
  double r = norm(p - m.centre);
  for (int k = 0; k <= 10; ++k) {
    double t = k / 10.0;
    Vec2 q = applyScrew(p, m, t);
    EXPECT_NEAR(norm(q - m.centre), r, 1e-14);
    // The swept angle grows linearly in t.
    Vec2 r0 = p - m.centre, rq = q - m.centre;
    EXPECT_NEAR(std::atan2(cross(r0, rq), dot(r0, rq)), 1.3 * t, 1e-12);
    // Velocity is tangent, with speed |dθ| r.
    Vec2 v = screwVelocity(p, m, t);
    EXPECT_NEAR(dot(v, rq), 0.0, 1e-14);
    EXPECT_NEAR(norm(v), 1.3 * r, 1e-12);
  }
  EXPECT_GE(screwSweep(m, p, 0.0), norm(applyScrew(p, m, 1.0) - p));
  // Scaling a screw composes: half then half equals the whole.
  Pose2 a{0.05, 0.02, 0.3};
  Pose2 h = applyScrew(applyScrew(a, scaledScrew(m, 0.5), 1.0), scaledScrew(m, 0.5), 1.0);
  Pose2 w = applyScrew(a, m, 1.0);
  EXPECT_NEAR(h.x, w.x, 1e-14);
  EXPECT_NEAR(h.y, w.y, 1e-14);
  EXPECT_NEAR(h.theta, w.theta, 1e-14);
}
