#include "core/geom/trace.h"

#include <gtest/gtest.h>

#include <random>

using namespace lcnp;

namespace {

Polygon square(Vec2 c, double s) {
  double h = s / 2;
  return Polygon{{{c.x - h, c.y - h}, {c.x + h, c.y - h}, {c.x + h, c.y + h}, {c.x - h, c.y + h}}, {}};
}

Polygon lPolygon() {  // arms 1 × 3, not centred
  return Polygon{{{0, 0}, {3, 0}, {3, 1}, {1, 1}, {1, 3}, {0, 3}}, {}};
}

double traceArea(const Trace& t) {
  double a = 0;
  for (const Move& m : t.moves) a += cross(m.p, m.p + m.d);
  return 0.5 * a;
}

// Brute-force membership in a ⊕ b: p − b meets a.
bool inSum(const Polygon& a, const Polygon& b, Vec2 p) {
  Polygon nb = negated(b);
  return polygonsOverlap(a, translated(nb, p));
}

// Compares non-zero winding of the convolution with brute force on random points away from the
// boundary; returns the number of points compared.
int compareWithBruteForce(const std::vector<Move>& conv, const Polygon& a, const Polygon& b, int samples, unsigned seed) {
  Box2 ba = bounds(a), bb = bounds(b);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(ba.xmin + bb.xmin - 0.5, ba.xmax + bb.xmax + 0.5),
      uy(ba.ymin + bb.ymin - 0.5, ba.ymax + bb.ymax + 0.5);
  int compared = 0;
  for (int s = 0; s < samples; ++s) {
    Vec2 p{ux(rng), uy(rng)};
    bool near = false;
    for (const Move& m : conv) near = near || pointSegmentDistance(p, m.p, m.p + m.d) < 1e-6;
    if (near) continue;
    EXPECT_EQ(windingNumber(conv, p) != 0, inSum(a, b, p)) << "at " << p.x << ", " << p.y;
    ++compared;
  }
  return compared;
}

}  // namespace

TEST(Trace, SquareHasFourConvexTurns) {
  Trace t = traceOf(square({0, 0}, 2));
  ASSERT_EQ(t.moves.size(), 4u);
  ASSERT_EQ(t.turns.size(), 4u);
  ASSERT_EQ(t.cycles, std::vector<int>{0});
  for (const Turn& u : t.turns) EXPECT_TRUE(u.convex);
  // First vertex (−1, −1): comes in going down (3π/2), leaves going right (0).
  EXPECT_NEAR(t.turns[0].alpha, 1.5 * kPi, 1e-12);
  EXPECT_NEAR(t.turns[0].beta, 0, 1e-12);
  EXPECT_NEAR(t.moves[0].d.x, 2, 1e-12);
  EXPECT_NEAR(t.moves[0].d.y, 0, 1e-12);
  EXPECT_NEAR(moveAngle(t.moves[1].d), 0.5 * kPi, 1e-12);
}

TEST(Trace, ClockwiseInputIsNormalized) {
  Polygon p = square({0, 0}, 2);
  std::reverse(p.outer.begin(), p.outer.end());
  Trace t = traceOf(p);
  EXPECT_GT(traceArea(t), 0);
  for (const Turn& u : t.turns) EXPECT_TRUE(u.convex);
}

TEST(Trace, LShapeHasOneConcaveTurn) {
  Trace t = traceOf(lPolygon());
  int concave = 0;
  for (size_t i = 0; i < t.turns.size(); ++i)
    if (!t.turns[i].convex) {
      ++concave;
      EXPECT_EQ(t.turns[i].p, (Vec2{1, 1}));
    }
  EXPECT_EQ(concave, 1);
}

TEST(Trace, HolesJoinedByInnerEdges) {
  Polygon p = square({0, 0}, 4);
  p.holes.push_back(square({0.5, 0}, 1).outer);  // CCW here; traceOf makes it CW
  Trace t = traceOf(p);
  ASSERT_EQ(t.moves.size(), 10u);  // 4 outer + 4 hole + inner edge both ways
  int inner = 0;
  for (const Move& m : t.moves) inner += m.inner;
  EXPECT_EQ(inner, 2);
  EXPECT_NEAR(traceArea(t), 16 - 1, 1e-12);
  EXPECT_EQ(windingNumber(t.moves, {0.5, 0}), 0);   // in the hole
  EXPECT_EQ(windingNumber(t.moves, {-1.5, 1.5}), 1);
  // The trace is closed: each move starts where the previous one ends.
  for (size_t i = 0; i < t.moves.size(); ++i) {
    const Move& a = t.moves[i];
    const Move& b = t.moves[(i + 1) % t.moves.size()];
    EXPECT_NEAR(norm(a.p + a.d - b.p), 0, 1e-12);
  }
}

TEST(Trace, NegatedTraceIsRotatedReflection) {
  Polygon l = lPolygon();
  Trace t = negatedTrace(l, kPi / 2);
  ASSERT_EQ(t.moves.size(), 6u);
  // −P turned by 90°: vertex (3, 0) → (−3, 0) → (0, −3).
  EXPECT_NEAR(t.moves[1].p.x, 0, 1e-12);
  EXPECT_NEAR(t.moves[1].p.y, -3, 1e-12);
  EXPECT_GT(traceArea(t), 0);  // a point reflection keeps the orientation
}

TEST(Convolution, TwoSquaresGiveSquareOfSummedSize) {
  Trace a = traceOf(square({1, 2}, 2)), b = traceOf(square({0, 0}, 1));
  std::vector<Move> c = convolveMoves(a, b);
  EXPECT_EQ(c.size(), 8u);  // each edge once: parallel edges are not doubled
  Trace t = orderIntoTrace(c);
  EXPECT_EQ(t.cycles.size(), 1u);
  EXPECT_NEAR(traceArea(t), 9.0, 1e-12);
  EXPECT_EQ(windingNumber(c, {1, 2}), 1);
  EXPECT_EQ(windingNumber(c, {2.4, 3.4}), 1);
  EXPECT_EQ(windingNumber(c, {2.6, 2}), 0);
  Box2 bx{1e9, 1e9, -1e9, -1e9};
  for (const Move& m : c) {
    bx.xmin = std::min(bx.xmin, m.p.x);
    bx.xmax = std::max(bx.xmax, m.p.x);
    bx.ymin = std::min(bx.ymin, m.p.y);
    bx.ymax = std::max(bx.ymax, m.p.y);
  }
  EXPECT_NEAR(bx.xmin, -0.5, 1e-12);
  EXPECT_NEAR(bx.xmax, 2.5, 1e-12);
  EXPECT_NEAR(bx.ymax, 3.5, 1e-12);
}

TEST(Convolution, TriangleAndSquareIsHullOfVertexSums) {
  Polygon tri{{{0, 0}, {2, 0.3}, {0.7, 1.6}}, {}};
  Polygon sq = square({0.2, -0.1}, 0.8);
  std::vector<Move> c = convolveMoves(traceOf(tri), traceOf(sq));
  EXPECT_EQ(c.size(), 7u);
  std::vector<Vec2> sums;
  for (Vec2 p : tri.outer)
    for (Vec2 q : sq.outer) sums.push_back(p + q);
  Polygon hull{convexHull(sums), {}};
  Trace t = orderIntoTrace(c);
  EXPECT_NEAR(traceArea(t), area(hull), 1e-12);
  EXPECT_GT(compareWithBruteForce(c, tri, sq, 400, 1), 300);
}

TEST(Convolution, NonConvexLWithTriangleMatchesBruteForce) {
  Polygon l = lPolygon();
  Polygon tri{{{0, 0}, {0.8, 0.1}, {0.3, 0.9}}, {}};
  std::vector<Move> c = convolveMoves(traceOf(l), negatedTrace(tri, 0.4));
  Polygon m = transformed(negated(tri), {0, 0, 0.4});
  EXPECT_GT(compareWithBruteForce(c, l, m, 600, 2), 500);
  // Both non-convex: the L with itself.
  std::vector<Move> c2 = convolveMoves(traceOf(l), negatedTrace(l, 1.0));
  Polygon m2 = transformed(negated(l), {0, 0, 1.0});
  EXPECT_GT(compareWithBruteForce(c2, l, m2, 600, 3), 500);
  Trace t2 = orderIntoTrace(c2);
  EXPECT_EQ(t2.moves.size(), c2.size());
}

TEST(Convolution, PolygonWithHoleKeepsTheHoleWhenTheObjectFits) {
  Polygon frame = square({0, 0}, 6);
  frame.holes.push_back(square({0, 0}, 4).outer);
  Polygon small = square({0, 0}, 1);
  std::vector<Move> c = convolveMoves(traceOf(frame), negatedTrace(small, 0.3));
  Polygon m = transformed(negated(small), {0, 0, 0.3});
  EXPECT_EQ(windingNumber(c, {0, 0}), 0);  // the object fits in the hole
  EXPECT_GT(compareWithBruteForce(c, frame, m, 600, 4), 500);
  // An object too big for the hole fills it.
  Polygon big = square({0, 0}, 4.5);
  std::vector<Move> c2 = convolveMoves(traceOf(frame), negatedTrace(big, 0));
  EXPECT_NE(windingNumber(c2, {0.01, 0.02}), 0);
}

TEST(Convolution, OrderIntoTraceClosesAndComposes) {
  Polygon a = square({0, 0}, 1);
  Polygon b{{{0, 0}, {1, 0}, {0, 1}}, {}};
  Polygon c{{{0, 0}, {0.5, -0.5}, {1, 0}, {0.5, 0.7}}, {}};
  Trace ab = orderIntoTrace(convolveMoves(traceOf(a), traceOf(b)));
  ASSERT_EQ(ab.cycles.size(), 1u);
  for (size_t i = 0; i < ab.moves.size(); ++i) {
    const Move& m = ab.moves[i];
    const Move& n = ab.moves[(i + 1) % ab.moves.size()];
    EXPECT_NEAR(norm(m.p + m.d - n.p), 0, 1e-12);
    EXPECT_EQ(ab.turns[(i + 1) % ab.moves.size()].p, n.p);
  }
  // (a ⊕ b) ⊕ c equals the hull of all triple vertex sums (all convex).
  std::vector<Move> abc = convolveMoves(ab, traceOf(c));
  std::vector<Vec2> sums;
  for (Vec2 p : a.outer)
    for (Vec2 q : b.outer)
      for (Vec2 r : c.outer) sums.push_back(p + q + r);
  Polygon hull{convexHull(sums), {}};
  Trace t = orderIntoTrace(abc);
  EXPECT_NEAR(traceArea(t), area(hull), 1e-9);
  // Non-convex composition: (L ⊕ b) ⊕ c against L ⊕ (b ⊕ c) by brute force.
  Polygon l = lPolygon();
  Trace lb = orderIntoTrace(convolveMoves(traceOf(l), traceOf(b)));
  std::vector<Move> lbc = convolveMoves(lb, traceOf(c));
  std::vector<Vec2> bc;
  for (Vec2 q : b.outer)
    for (Vec2 r : c.outer) bc.push_back(q + r);
  EXPECT_GT(compareWithBruteForce(lbc, l, Polygon{convexHull(bc), {}}, 600, 5), 500);
}

TEST(Convolution, OrderIntoTraceRejectsOpenChains) {
  std::vector<Move> open{{{0, 0}, {1, 0}}, {{1, 0}, {0, 1}}};
  EXPECT_THROW(orderIntoTrace(open), std::invalid_argument);
}

TEST(Trace, SeveralHolesMakeOneClosedCycle) {
  Polygon p{{{0, 0}, {10, 0}, {10, 1}, {0, 1}}, {}};
  for (int k = 0; k < 3; ++k) p.holes.push_back(square({2.0 + 3 * k, 0.5}, 0.9).outer);
  Trace t = traceOf(p);
  ASSERT_EQ(t.moves.size(), size_t(4 + 3 * 4 + 3 * 2));
  int inner = 0;
  for (size_t i = 0; i < t.moves.size(); ++i) {
    inner += t.moves[i].inner;
    const Move& a = t.moves[i];
    EXPECT_NEAR(norm(a.p + a.d - t.moves[(i + 1) % t.moves.size()].p), 0, 1e-12);
  }
  EXPECT_EQ(inner, 6);
  EXPECT_NEAR(traceArea(t), 10 - 3 * 0.81, 1e-9);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(windingNumber(t.moves, {2.0 + 3 * k, 0.5}), 0);
  EXPECT_EQ(windingNumber(t.moves, {0.5, 0.5}), 1);
  // Inner edges cross no loop edge.
  for (const Move& m : t.moves) {
    if (!m.inner) continue;
    for (const Move& e : t.moves)
      if (!e.inner && !(e.p == m.p) && !(e.p + e.d == m.p) && !(e.p == m.p + m.d) && !(e.p + e.d == m.p + m.d))
        EXPECT_FALSE(segmentsIntersect(m.p, m.p + m.d, e.p, e.p + e.d));
  }
}
