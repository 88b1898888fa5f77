// Collision features on hand-made cases: type A / B, vertex and edge indices, times, misses.
#include "core/push/collide.h"
#include "test_collide_util.h"

#include <gtest/gtest.h>

using namespace lcnp;
using namespace lcnp::testing_collide;

namespace {
// Object square of side 0.1 (vertices 0 (−,−), 1 (+,−), 2 (+,+), 3 (−,+)); obstacle edge 3 of a box is
// its left side (from (x0, y1) to (x0, y0)).
const Polygon kSquare = square(0.1);
}

TEST(CollideFeatures, FaceOnFaceTranslationIsTypeBAtTheRightTime) {
  std::vector<Obstacle> obs{boxObstacle("wall", 0.2, -0.5, 0.3, 0.5)};
  auto toc = firstContact(kSquare, Pose2{0, 0, 0}, screwTranslation({0.3, 0}), obs);
  ASSERT_TRUE(toc);
  EXPECT_NEAR(toc->t, 0.5, 1e-12);
  const CollisionContact& c = toc->contact.contact;
  EXPECT_EQ(c.type, 'B');
  EXPECT_TRUE(c.vertex == 1 || c.vertex == 2);
  EXPECT_EQ(c.edge, 3);
  EXPECT_EQ(c.obstacle_id, "wall");
  EXPECT_NEAR(c.point.x, 0.2, 1e-12);
  EXPECT_NEAR(toc->contact.normal.x, -1.0, 1e-12);  // out of the wall, toward the object
}

TEST(CollideFeatures, ObstacleTipOnObjectFaceIsTypeA) {
  Obstacle tri;
  tri.id = "tip";
  tri.polygon.outer = {{0.2, 0.0}, {0.3, -0.05}, {0.3, 0.05}};
  auto toc = firstContact(kSquare, Pose2{0, 0, 0}, screwTranslation({0.3, 0}), {tri});
  ASSERT_TRUE(toc);
  EXPECT_NEAR(toc->t, 0.5, 1e-12);
  EXPECT_EQ(toc->contact.contact.type, 'A');
  EXPECT_EQ(toc->contact.contact.vertex, 0);  // the tip
  EXPECT_EQ(toc->contact.contact.edge, 1);    // the square's right edge
  EXPECT_NEAR(toc->contact.contact.point.x, 0.2, 1e-12);
  EXPECT_NEAR(toc->contact.contact.point.y, 0.0, 1e-12);
  EXPECT_NEAR(toc->contact.normal.x, -1.0, 1e-12);  // minus the object's outward normal
}

TEST(CollideFeatures, RotatingBarHitsWithItsLeadingVertexOnTheArc) {
  Polygon bar{boxLoop(-0.1, -0.005, 0.1, 0.005), {}};
  std::vector<Obstacle> obs{boxObstacle("post", 0.0, 0.06, 0.2, 0.1)};
  auto toc = firstContact(bar, Pose2{0, 0, 0}, screwAbout({0, 0}, 1.0), obs);
  ASSERT_TRUE(toc);
  double r = std::hypot(0.1, 0.005);
  double phi = std::asin(0.06 / r) - std::atan2(0.005, 0.1);
  EXPECT_NEAR(toc->t, phi, 1e-12);
  EXPECT_EQ(toc->contact.contact.type, 'B');
  EXPECT_EQ(toc->contact.contact.vertex, 2);
  EXPECT_EQ(toc->contact.contact.edge, 0);  // the post's bottom edge
  EXPECT_NEAR(toc->contact.contact.point.y, 0.06, 1e-12);
  // The same obstacle vertex against the turning bar's face: clockwise, the bar's bottom-left corner
  // (−0.1, −0.005) swings up at x < 0 and misses; the post's corner (0, 0.06) lies on the bar's top
  // edge only after ~85°, later than the vertex hit, so type B still wins above.
}

TEST(CollideFeatures, ObstacleVertexMovesOnAnArcRelativeToTheObject) {
  // The bar turns clockwise under a point obstacle above its right half: type A, the obstacle's
  // bottom vertex meets the bar's top edge.
  Polygon bar{boxLoop(-0.1, -0.005, 0.1, 0.005), {}};
  Obstacle post;
  post.id = "spike";
  post.polygon.outer = {{-0.05, 0.03}, {-0.04, 0.1}, {-0.06, 0.1}};
  auto toc = firstContact(bar, Pose2{0, 0, 0}, screwAbout({0, 0}, -1.0), {post});
  ASSERT_TRUE(toc);
  EXPECT_EQ(toc->contact.contact.type, 'A');
  EXPECT_EQ(toc->contact.contact.vertex, 0);
  EXPECT_EQ(toc->contact.contact.edge, 2);  // top edge (+,+) → (−,+)
  // The vertex (−0.05, 0.03) lies on the top edge's line rotated by −φ when its distance from the
  // line through the origin equals 0.005: φ = atan2(0.03, 0.05)... solved: angle of q minus angle of
  // the edge point at radius |q| (asin(0.005/|q|)), measured from the −x axis.
  double rq = std::hypot(0.05, 0.03);
  double aq = std::atan2(0.03, -0.05);            // angle of q
  double ae = kPi - std::asin(0.005 / rq);         // edge point at radius |q|, left half
  EXPECT_NEAR(toc->t, ae - aq, 1e-12);
}

TEST(CollideFeatures, HoleEdgesCount) {
  Obstacle pen;
  pen.id = "pen";
  pen.polygon.outer = boxLoop(-0.5, -0.5, 0.5, 0.5);
  pen.polygon.holes = {boxLoop(-0.3, -0.3, 0.3, 0.3)};
  auto toc = firstContact(kSquare, Pose2{0, 0, 0}, screwTranslation({0.4, 0}), {pen});
  ASSERT_TRUE(toc);
  EXPECT_NEAR(toc->t, 0.25 / 0.4, 1e-12);
  EXPECT_EQ(toc->contact.contact.type, 'B');
  EXPECT_GE(toc->contact.contact.edge, 4);  // an edge of the hole loop
  EXPECT_NEAR(toc->contact.normal.x, -1.0, 1e-12);
}

TEST(CollideFeatures, MissesAreNotReported) {
  std::vector<Obstacle> obs{boxObstacle("wall", 0.2, -0.5, 0.3, 0.5)};
  EXPECT_FALSE(firstContact(kSquare, Pose2{0, 0, 0}, screwTranslation({0.1, 0}), obs));    // stops short
  EXPECT_FALSE(firstContact(kSquare, Pose2{0, 0, 0}, screwTranslation({-0.3, 0.2}), obs)); // moves away
  EXPECT_FALSE(firstContact(kSquare, Pose2{0, 0, 0}, screwAbout({0, 0}, 3.0), obs));      // spins in place
  EXPECT_FALSE(firstContact(kSquare, Pose2{0, 0, 0}, screwAbout({0, 1.0}, -0.1), obs));   // arcs left
  EXPECT_FALSE(firstContact(kSquare, Pose2{0, 0, 0}, screwAbout({0, 1.0}, 0.1), obs));    // right, short
}

TEST(CollideFeatures, RestingContactsBlockOnlyWhenMovingIn) {
  std::vector<Obstacle> obs{boxObstacle("wall", 0.2, -0.5, 0.3, 0.5)};
  Pose2 touching{0.15, 0, 0};  // right face on the wall
  auto in = firstContact(kSquare, touching, screwTranslation({0.01, 0.01}), obs);
  ASSERT_TRUE(in);
  EXPECT_EQ(in->t, 0.0);
  EXPECT_FALSE(firstContact(kSquare, touching, screwTranslation({0, 0.05}), obs));     // slides
  EXPECT_FALSE(firstContact(kSquare, touching, screwTranslation({-0.01, 0.03}), obs)); // leaves
  // Turning about the bottom-right vertex (on the wall): the top-right vertex swings away (CCW) or
  // into the wall (CW).
  EXPECT_FALSE(firstContact(kSquare, touching, screwAbout({0.2, -0.05}, 0.2), obs));
  auto cw = firstContact(kSquare, touching, screwAbout({0.2, -0.05}, -0.2), obs);
  ASSERT_TRUE(cw);
  EXPECT_EQ(cw->t, 0.0);
  EXPECT_EQ(cw->contact.contact.vertex, 2);
  // A rotation whose centre is inside the wall, tangent at the touching vertex: the arc curves in.
  auto curve = firstContact(kSquare, touching, screwAbout({0.3, -0.05}, 0.1), obs);
  ASSERT_TRUE(curve);
  EXPECT_NEAR(curve->t, 0.0, 1e-12);
  EXPECT_EQ(curve->contact.contact.vertex, 1);
  // The mirror case (centre on the object's side) curves out: no contact.
  EXPECT_FALSE(firstContact(kSquare, touching, screwAbout({0.1, -0.05}, 0.1), obs));
}

TEST(CollideFeatures, ContactsAtAndPenetrates) {
  std::vector<Obstacle> obs{boxObstacle("wall", 0.2, -0.5, 0.3, 0.5)};
  auto cs = contactsAt(kSquare, Pose2{0.15, 0, 0}, obs, 1e-9);
  ASSERT_EQ(cs.size(), 2u);
  for (const CollisionContact& c : cs) {
    EXPECT_EQ(c.type, 'B');
    EXPECT_EQ(c.edge, 3);
  }
  EXPECT_TRUE(contactsAt(kSquare, Pose2{0.1, 0, 0}, obs, 1e-9).empty());
  EXPECT_FALSE(penetrates(kSquare, Pose2{0.15, 0, 0}, obs));       // touching only
  EXPECT_TRUE(penetrates(kSquare, Pose2{0.15 + 1e-6, 0, 0}, obs));
  EXPECT_TRUE(penetrates(kSquare, Pose2{0.25, 0, 0.3}, obs));        // deep
  // A cross: no vertex inside the other, edges cross.
  Polygon thin{boxLoop(-0.01, -0.2, 0.01, 0.2), {}};
  std::vector<Obstacle> bar{boxObstacle("bar", -0.2, -0.01, 0.2, 0.01)};
  EXPECT_TRUE(penetrates(thin, Pose2{0, 0, 0}, bar));
}
