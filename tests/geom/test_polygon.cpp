#include "core/geom/polygon.h"

#include <gtest/gtest.h>

using namespace lcnp;

static Polygon unitSquare() { return Polygon{{{0, 0}, {1, 0}, {1, 1}, {0, 1}}, {}}; }

TEST(Polygon, AreaAndCentroidOfSquareWithHole) {
  Polygon p{{{0, 0}, {4, 0}, {4, 4}, {0, 4}}, {{{1, 1}, {1, 2}, {2, 2}, {2, 1}}}};
  EXPECT_DOUBLE_EQ(area(p), 15.0);
  Vec2 c = areaCentroid(p);
  // Moments: (16·2 − 1·1.5) / 15 in both axes.
  EXPECT_NEAR(c.x, (32.0 - 1.5) / 15.0, 1e-12);
  EXPECT_NEAR(c.y, (32.0 - 1.5) / 15.0, 1e-12);
}

TEST(Polygon, NormalizeOrientationMakesOuterCcwAndHolesCw) {
  Polygon p{{{0, 0}, {0, 4}, {4, 4}, {4, 0}}, {{{1, 1}, {2, 1}, {2, 2}, {1, 2}}}};
  normalizeOrientation(p);
  EXPECT_GT(signedArea(p.outer), 0);
  EXPECT_LT(signedArea(p.holes[0]), 0);
}

TEST(Polygon, TransformRoundTrip) {
  Pose2 pose{0.3, -0.2, 1.1};
  Vec2 v{0.05, 0.02};
  Vec2 w = transformPoint(pose, v);
  Vec2 back = inverseTransformPoint(pose, w);
  EXPECT_NEAR(back.x, v.x, 1e-15);
  EXPECT_NEAR(back.y, v.y, 1e-15);
  Pose2 r = relative(pose, compose(pose, Pose2{0.1, 0.2, 0.3}));
  EXPECT_NEAR(r.x, 0.1, 1e-12);
  EXPECT_NEAR(r.y, 0.2, 1e-12);
  EXPECT_NEAR(r.theta, 0.3, 1e-12);
}

TEST(Polygon, PointInPolygonRespectsHoles) {
  Polygon p{{{0, 0}, {4, 0}, {4, 4}, {0, 4}}, {{{1, 1}, {1, 2}, {2, 2}, {2, 1}}}};
  EXPECT_TRUE(pointInPolygon(p, {0.5, 0.5}));
  EXPECT_FALSE(pointInPolygon(p, {1.5, 1.5}));
  EXPECT_FALSE(pointInPolygon(p, {5, 1}));
  EXPECT_TRUE(pointInPolygon(p, {4, 2}));  // boundary is inside
}

TEST(Polygon, LoopProblemsAreNamed) {
  EXPECT_FALSE(loopProblem(unitSquare().outer).has_value());
  Loop bowtie{{0, 0}, {1, 1}, {1, 0}, {0, 1}};
  auto r = loopProblem(bowtie);
  ASSERT_TRUE(r.has_value());
  EXPECT_NE(r->find("intersects itself"), std::string::npos);
  EXPECT_TRUE(loopProblem(Loop{{0, 0}, {1, 0}}).has_value());
  Loop nan{{0, 0}, {1, 0}, {std::nan(""), 1}};
  EXPECT_NE(loopProblem(nan)->find("finite"), std::string::npos);
}

TEST(Polygon, HoleOutsideOuterIsAProblem) {
  Polygon p{{{0, 0}, {1, 0}, {1, 1}, {0, 1}}, {{{2, 2}, {2, 3}, {3, 3}, {3, 2}}}};
  auto r = polygonProblem(p);
  ASSERT_TRUE(r.has_value());
  EXPECT_NE(r->find("outside"), std::string::npos);
}

TEST(Polygon, ConvexHullDropsInteriorAndCollinear) {
  std::vector<Vec2> pts{{0, 0}, {2, 0}, {1, 0}, {2, 2}, {0, 2}, {1, 1}, {0, 1}};
  Loop h = convexHull(pts);
  ASSERT_EQ(h.size(), 4u);
  EXPECT_GT(signedArea(h), 0);
  EXPECT_DOUBLE_EQ(signedArea(h), 4.0);
}

TEST(Polygon, OverlapAndContainment) {
  Polygon a = unitSquare();
  Polygon inner{{{0.4, 0.4}, {0.6, 0.4}, {0.6, 0.6}, {0.4, 0.6}}, {}};
  Polygon far = translated(a, {3, 0});
  EXPECT_TRUE(polygonsOverlap(a, inner));
  EXPECT_TRUE(polygonsOverlap(inner, a));
  EXPECT_FALSE(polygonsOverlap(a, far));
}

TEST(Polygon, WallRectangleIsCentredOnSegment) {
  Loop r = wallRectangle({0, 0}, {1, 0}, 0.2);
  EXPECT_NEAR(std::abs(signedArea(r)), 0.2, 1e-12);
  Box2 b = bounds(r);
  EXPECT_NEAR(b.ymin, -0.1, 1e-12);
  EXPECT_NEAR(b.ymax, 0.1, 1e-12);
}
