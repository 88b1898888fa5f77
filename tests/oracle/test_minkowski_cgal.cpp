// Oracle: the trace convolution (§4.2.4) against CGAL's exact Minkowski_sum_2 (Epeck, reduced
// convolution) on random polygon pairs, and the occupancy grid against the CGAL-derived grid.
#include "cgal_cspace.h"
#include "../cspace/random_polygons.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <random>

using namespace lcnp;

namespace {

struct Case {
  Polygon obstacle, object;  // object in its own frame, centred on its centroid
  std::string kind;
};

// Convex, star-shaped (non-convex), with holes, and the L, in turn.
Case makeCase(std::mt19937& rng, int idx) {
  using namespace testpoly;
  std::uniform_int_distribution<int> nv(4, 11);
  Case c;
  switch (idx % 5) {
    case 0:
      c = {randomConvex(rng, {0.4, 0.3}, nv(rng), 0.2), centredOnCentroid(randomConvex(rng, {0, 0}, nv(rng), 0.08)), "convex-convex"};
      break;
    case 1:
      c = {randomStar(rng, {0.4, 0.3}, nv(rng), 0.06, 0.2), centredOnCentroid(randomConvex(rng, {0, 0}, nv(rng), 0.08)), "star-convex"};
      break;
    case 2:
      c = {randomStar(rng, {0.4, 0.3}, nv(rng), 0.06, 0.2), centredOnCentroid(randomStar(rng, {0, 0}, nv(rng), 0.03, 0.1)), "star-star"};
      break;
    case 3:
      c = {randomFrame(rng, {0.4, 0.3}, 0.5, 0.3, 1 + idx % 3), lShape(0.015 + 0.01 * (idx % 4)), "holes-L"};
      break;
    default: {
      Polygon obj = randomFrame(rng, {0, 0}, 0.16, 0.12, 1);
      c = {randomStar(rng, {0.4, 0.3}, nv(rng), 0.05, 0.15), centredOnCentroid(obj), "star-object-with-hole"};
      break;
    }
  }
  return c;
}

double distanceToMoves(Vec2 p, const std::vector<Move>& moves) {
  double d = 1e300;
  for (const Move& m : moves) d = std::min(d, pointSegmentDistance(p, m.p, m.p + m.d));
  return d;
}

}  // namespace

TEST(MinkowskiOracle, ConvolutionEnclosesTheCgalSum) {
  std::mt19937 rng(20260613);
  int pairs = 0, vertices = 0, samples = 0, slices = 0;
  for (int idx = 0; idx < 60; ++idx) {
    Case c = makeCase(rng, idx);
    ASSERT_FALSE(polygonProblem(c.obstacle).has_value()) << c.kind;
    ASSERT_FALSE(polygonProblem(c.object).has_value()) << c.kind;
    ++pairs;
    for (double th : {0.0, 0.7, 2.2, 4.0}) {
      ++slices;
      std::vector<Move> conv = convolveMoves(traceOf(c.obstacle), negatedTrace(c.object, th));
      cgal::CPwh sum = cgal::cobstacle(c.obstacle, c.object, th);
      const Box2 b = bounds(c.obstacle);
      const double scale = std::max({std::abs(b.xmax), std::abs(b.ymax), std::abs(b.xmin), std::abs(b.ymin), 1.0});
      // Every CGAL boundary vertex lies on the convolution.
      for (const Move& m : cgal::boundaryMoves(sum)) {
        EXPECT_LT(distanceToMoves(m.p, conv), 1e-9 * scale) << c.kind << " idx " << idx << " θ " << th;
        ++vertices;
      }
      // Inside/outside agree at random points away from the boundary.
      Box2 nb = bounds(cgal::negatedRotated(c.object, th));
      std::uniform_real_distribution<double> ux(b.xmin + nb.xmin - 0.02, b.xmax + nb.xmax + 0.02),
          uy(b.ymin + nb.ymin - 0.02, b.ymax + nb.ymax + 0.02);
      for (int s = 0; s < 400; ++s) {
        Vec2 p{ux(rng), uy(rng)};
        if (distanceToMoves(p, conv) < 1e-9) continue;
        ASSERT_EQ(windingNumber(conv, p) != 0, cgal::contains(sum, p))
            << c.kind << " idx " << idx << " θ " << th << " at " << p.x << ", " << p.y;
        ++samples;
      }
    }
  }
  std::printf("oracle: %d pairs, %d slices, %d CGAL vertices on the convolution, %d sample points agree\n", pairs, slices,
              vertices, samples);
  EXPECT_GE(pairs, 50);
  EXPECT_GT(vertices, 1000);
  EXPECT_GT(samples, 80000);
}

TEST(MinkowskiOracle, GridMatchesCgalOutsideBoundaryCells) {
  std::mt19937 rng(77);
  int compared = 0, occupied = 0;
  for (int idx = 0; idx < 10; ++idx) {
    Case c = makeCase(rng, idx);
    std::vector<Polygon> obs{c.obstacle};
    // A second obstacle so the per-obstacle fills are combined too.
    obs.push_back(testpoly::randomStar(rng, {0.15, 0.65}, 7, 0.04, 0.1));
    GridSpec spec{64, 64, 8, {0, 0, 0.8, 0.8}};  // slices every 45°: axis-parallel edges meet
    OccupancyGrid ours = buildOccupancy(c.object, obs, spec);
    std::vector<uint8_t> crossed;
    OccupancyGrid truth = cgal::buildOccupancyCgal(c.object, obs, spec, &crossed);
    // Independent truth at the cell centre: CGAL membership in any C-obstacle of the slice.
    for (int k = 0; k < spec.nt; ++k) {
      std::vector<cgal::CPwh> sums;
      for (const Polygon& o : obs) sums.push_back(cgal::cobstacle(o, c.object, k * spec.dtheta()));
      for (int j = 0; j < spec.ny; ++j)
        for (int i = 0; i < spec.nx; ++i) {
          const size_t n = spec.index({i, j, k});
          if (crossed[n]) continue;
          Pose2 p = spec.cellCentre({i, j, k});
          bool inSum = false;
          for (const cgal::CPwh& s : sums) inSum = inSum || cgal::contains(s, {p.x, p.y});
          if (!inSum && truth.occ[n]) continue;  // off the table (tested in test_cspace)
          ASSERT_EQ(ours.occ[n] != 0, inSum) << c.kind << " idx " << idx << " cell " << i << " " << j << " " << k;
          ASSERT_EQ(ours.occ[n], truth.occ[n]);
          ++compared;
          occupied += ours.occ[n];
        }
    }
  }
  std::printf("oracle: %d cells outside CGAL boundary cells agree (%d occupied)\n", compared, occupied);
  EXPECT_GT(compared, 150000);
  EXPECT_GT(occupied, 5000);
}
