// The O(n log n) validity checks (core/geom/segment_sweep.h) against the O(n²) ones they replaced
// (polygon_brute_force.h) on many random polygons, valid and invalid, most of them on a small integer
// grid so that collinear edges, touching vertices and vertices on edges are common; and the caps.
#include "polygon_brute_force.h"

#include "core/geom/polygon.h"
#include "core/geom/segment_sweep.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <random>

using namespace lcnp;

namespace {

using Rng = std::mt19937_64;

Vec2 gridPoint(Rng& rng, int size) { return {double(rng() % size), double(rng() % size)}; }

// Points on a grid sorted by angle around a centre: mostly simple, often with collinear or touching parts.
Loop gridStar(Rng& rng, size_t n, int size) {
  const Vec2 c{size / 2.0 + 0.25, size / 2.0 + 0.125};
  Loop l;
  for (size_t i = 0; i < n; ++i) l.push_back(gridPoint(rng, size));
  std::sort(l.begin(), l.end(), [&](Vec2 a, Vec2 b) { return std::atan2(a.y - c.y, a.x - c.x) < std::atan2(b.y - c.y, b.x - c.x); });
  l.erase(std::unique(l.begin(), l.end()), l.end());
  return l;
}

Loop randomLoop(Rng& rng) {
  const size_t n = 3 + rng() % 9;
  switch (rng() % 4) {
    case 0: {  // any points: mostly crossing
      Loop l;
      for (size_t i = 0; i < n; ++i) l.push_back(gridPoint(rng, 5));
      return l;
    }
    case 1: return gridStar(rng, n, 6);
    case 2: {  // a star, then one vertex moved onto another vertex or onto an edge's midpoint
      Loop l = gridStar(rng, n + 2, 8);
      if (l.size() < 4) return l;
      const size_t i = rng() % l.size(), j = rng() % l.size();
      if (rng() % 2) l[i] = l[j];
      else l[i] = 0.5 * (l[j] + l[(j + 1) % l.size()]);
      return l;
    }
    default: {  // a star of real coordinates, sometimes with two vertices swapped
      Loop l = brute::starPolygon(n, rng);
      if (rng() % 2) std::swap(l[rng() % n], l[rng() % n]);
      return l;
    }
  }
}

bool meetsBrute(const std::vector<Segment2>& s) {
  for (size_t i = 0; i < s.size(); ++i)
    for (size_t j = i + 1; j < s.size(); ++j)
      if (segmentsIntersect(s[i].a, s[i].b, s[j].a, s[j].b)) return true;
  return false;
}

} // namespace

TEST(SegmentSweep, FindsAMeetingPairExactlyWhenOneExists) {
  Rng rng(7);
  int meeting = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    std::vector<Segment2> segs;
    const size_t n = 2 + rng() % 7;
    const int size = 3 + int(rng() % 6);
    while (segs.size() < n) {
      Segment2 s{gridPoint(rng, size), gridPoint(rng, size)};
      if (!(s.a == s.b)) segs.push_back(s);
    }
    auto found = findMeetingPair(segs, [&](size_t i, size_t j) {
      return segmentsIntersect(segs[i].a, segs[i].b, segs[j].a, segs[j].b);
    });
    const bool brute = meetsBrute(segs);
    ASSERT_EQ(found.has_value(), brute) << "trial " << trial;
    if (found) {
      EXPECT_LT(found->first, found->second);
      EXPECT_TRUE(segmentsIntersect(segs[found->first].a, segs[found->first].b, segs[found->second].a, segs[found->second].b));
    }
    meeting += brute;
  }
  EXPECT_GT(meeting, 2000);  // both outcomes are well represented
  EXPECT_LT(meeting, 18000);
}

TEST(PolygonSweep, LoopValidityAgreesWithTheBruteForceCheck) {
  Rng rng(11);
  int valid = 0, invalid = 0;
  for (int trial = 0; trial < 40000; ++trial) {
    const Loop l = randomLoop(rng);
    const auto fast = loopProblem(l), slow = brute::loopProblem(l);
    ASSERT_EQ(fast.has_value(), slow.has_value())
        << "trial " << trial << ": sweep says " << fast.value_or("valid") << ", brute force " << slow.value_or("valid");
    (fast ? invalid : valid)++;
  }
  EXPECT_GT(valid, 5000);
  EXPECT_GT(invalid, 5000);
}

TEST(PolygonSweep, PolygonWithHolesValidityAgreesWithTheBruteForceCheck) {
  Rng rng(13);
  int valid = 0, invalid = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    Polygon p;
    p.outer = rng() % 3 ? gridStar(rng, 6 + rng() % 6, 10) : randomLoop(rng);
    const size_t holes = 1 + rng() % 3;
    for (size_t h = 0; h < holes; ++h) {
      Loop hole = gridStar(rng, 3 + rng() % 3, 4);
      const Vec2 off{double(rng() % 7), double(rng() % 7)};
      for (Vec2& v : hole) v += off;
      std::reverse(hole.begin(), hole.end());
      p.holes.push_back(hole);
    }
    const auto fast = polygonProblem(p), slow = brute::polygonProblem(p);
    ASSERT_EQ(fast.has_value(), slow.has_value())
        << "trial " << trial << ": sweep says " << fast.value_or("valid") << ", brute force " << slow.value_or("valid");
    (fast ? invalid : valid)++;
  }
  EXPECT_GT(valid, 300);
  EXPECT_GT(invalid, 2000);
}

TEST(PolygonSweep, LargeStarsAreSimpleAndOneSwapMakesThemCross) {
  Rng rng(17);
  for (size_t n : {1000u, 3000u}) {
    Loop l = brute::starPolygon(n, rng);
    EXPECT_FALSE(loopProblem(l)) << *loopProblem(l);
    EXPECT_FALSE(brute::loopProblem(l));
    std::swap(l[10], l[n / 2]);
    EXPECT_TRUE(loopProblem(l));
    EXPECT_TRUE(brute::loopProblem(l));
  }
}

TEST(PolygonSweep, TheMessagesNameTheMeetingEdges) {
  // A bow tie: edges 0 and 2 cross.
  EXPECT_EQ(loopProblem({{0, 0}, {1, 1}, {1, 0}, {0, 1}}), "the loop intersects itself (edges 0 and 2 meet)");
  Polygon p{{{0, 0}, {10, 0}, {10, 10}, {0, 10}}, {{{1, 1}, {1, 3}, {3, 3}, {3, 1}}, {{2, 2}, {2, 5}, {5, 5}, {5, 2}}}};
  EXPECT_EQ(polygonProblem(p), "hole 1: overlaps hole 0");
  p.holes[1] = {{5, 5}, {5, 10}, {7, 7}};
  EXPECT_EQ(polygonProblem(p), "hole 1: crosses or touches the outer loop");
  p.holes[1] = {{15, 5}, {15, 7}, {17, 7}};
  EXPECT_EQ(polygonProblem(p), "hole 1: lies outside the outer loop");
  p.holes[1] = {{6, 6}, {6, 8}, {8, 8}};
  EXPECT_FALSE(polygonProblem(p));
}

TEST(PolygonSweep, AMillionVerticesAreRefusedAtOnceAndAHundredThousandCheckedQuickly) {
  Rng rng(19);
  Loop big = brute::starPolygon(1000000, rng);
  auto t0 = std::chrono::steady_clock::now();
  auto why = loopProblem(big);
  ASSERT_TRUE(why);
  EXPECT_NE(why->find("more than the 100000 accepted"), std::string::npos) << *why;
  Loop cap = brute::starPolygon(kMaxPolygonVertices, rng);
  EXPECT_FALSE(polygonProblem(Polygon{cap, {}}));
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(s, 2.0) << "100,000 vertices took " << s << " s (the O(n²) check took minutes)";
  Polygon holes{{{0, 0}, {1, 0}, {1, 1}}, std::vector<Loop>(kMaxPolygonHoles + 1, Loop{{0.1, 0.1}, {0.2, 0.1}, {0.2, 0.15}})};
  EXPECT_NE(polygonProblem(holes).value_or("").find("holes, more than the 1000 accepted"), std::string::npos);
}
