#include "core/cspace/cspace.h"
#include "core/cspace/raster.h"
#include "random_polygons.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <random>
#include <thread>

using namespace lcnp;

namespace {

Polygon square(Vec2 c, double s) {
  double h = s / 2;
  return Polygon{{{c.x - h, c.y - h}, {c.x + h, c.y - h}, {c.x + h, c.y + h}, {c.x - h, c.y + h}}, {}};
}

// Brute force: the object at this pose overlaps an obstacle or leaves the workspace.
bool poseBlocked(const Polygon& obj, const std::vector<Polygon>& obstacles, const Box2& ws, Pose2 pose) {
  Polygon placed = transformed(obj, pose);
  for (Vec2 v : placed.outer)
    if (!ws.contains(v)) return true;
  for (const Polygon& o : obstacles)
    if (polygonsOverlap(o, placed)) return true;
  return false;
}

}  // namespace

TEST(CSpace, SquareAmongSquareHandCase) {
  GridSpec s{10, 10, 4, {0, 0, 1, 1}};
  std::vector<Polygon> obs{square({0.5, 0.5}, 0.2)};
  OccupancyGrid g = buildOccupancy(square({0, 0}, 0.2), obs, s);
  // C-obstacle [0.3, 0.7]²: cells 2..7 touch it (closed squares); the table edge leaves 1..8 free.
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 10; ++j)
      for (int i = 0; i < 10; ++i) {
        bool edge = i == 0 || i == 9 || j == 0 || j == 9;
        bool obstacle = i >= 2 && i <= 7 && j >= 2 && j <= 7;
        EXPECT_EQ(g.occupied({i, j, k}), edge || obstacle) << i << " " << j << " " << k;
      }
  EXPECT_EQ(g.occupiedCount(), size_t(4 * (36 + 36)));
}

TEST(CSpace, WorkspaceEdgeErodesByTheRotatedObject) {
  GridSpec s{20, 20, 4, {0, 0, 2, 2}};  // Δ = 0.1
  Polygon rect = square({0, 0}, 1);
  for (Vec2& v : rect.outer) v.x *= 0.3;  // 0.3 × 1
  OccupancyGrid g = buildOccupancy(rect, {}, s);
  // θ = 0: x ∈ [0.15, 1.85] → cells 2..17 (16); y ∈ [0.5, 1.5] → cells 5..14 (10).
  auto freeIn = [&](int k) {
    int n = 0;
    for (int j = 0; j < 20; ++j)
      for (int i = 0; i < 20; ++i) n += !g.occupied({i, j, k});
    return n;
  };
  EXPECT_EQ(freeIn(0), 16 * 10);
  EXPECT_EQ(freeIn(1), 10 * 16);  // 90°
  EXPECT_FALSE(g.occupied({2, 5, 0}));
  EXPECT_TRUE(g.occupied({1, 5, 0}));
  EXPECT_TRUE(g.occupied({2, 4, 0}));
  // An object larger than the table has no free pose.
  OccupancyGrid big = buildOccupancy(square({0, 0}, 2.5), {}, s);
  EXPECT_EQ(big.occupiedCount(), s.cellCount());
}

TEST(CSpace, FreeCellsAreFreeEverywhereInTheCell) {
  std::mt19937 rng(7);
  GridSpec s{48, 48, 12, {0, 0, 1, 1}};
  Polygon obj = testpoly::lShape(0.06);
  std::vector<Polygon> obs{testpoly::randomStar(rng, {0.3, 0.3}, 7, 0.05, 0.15), testpoly::randomConvex(rng, {0.7, 0.6}, 8, 0.12),
                           testpoly::randomFrame(rng, {0.4, 0.8}, 0.4, 0.15, 2)};
  OccupancyGrid g = buildOccupancy(obj, obs, s);
  std::uniform_real_distribution<double> u(0, 1);
  int checked = 0, occupiedCentres = 0;
  for (int k = 0; k < s.nt; k += 3)
    for (int j = 0; j < s.ny; j += 2)
      for (int i = 0; i < s.nx; i += 2) {
        Pose2 c = s.cellCentre({i, j, k});
        if (g.occupied({i, j, k})) {
          occupiedCentres += poseBlocked(obj, obs, s.workspace, c);
          continue;
        }
        for (int t = 0; t < 3; ++t) {  // random poses inside a free cell are free (conservative marking)
          Pose2 p{c.x + (u(rng) - 0.5) * s.dx(), c.y + (u(rng) - 0.5) * s.dy(), c.theta};
          EXPECT_FALSE(poseBlocked(obj, obs, s.workspace, p)) << i << " " << j << " " << k;
        }
        ++checked;
      }
  EXPECT_GT(checked, 500);
  EXPECT_GT(occupiedCentres, 500);
}

TEST(CSpace, OccupiedCellsAwayFromTheBoundaryHaveBlockedCentres) {
  std::mt19937 rng(11);
  GridSpec s{40, 40, 6, {0, 0, 1, 1}};
  Polygon obj = testpoly::lShape(0.05);
  std::vector<Polygon> obs{testpoly::randomStar(rng, {0.5, 0.5}, 9, 0.08, 0.2)};
  OccupancyGrid g = buildOccupancy(obj, obs, s);
  SliceRaster r(s);
  int compared = 0;
  for (int k = 0; k < s.nt; ++k) {
    std::vector<uint8_t> touched(size_t(s.nx) * s.ny, 0);
    r.markTouched(touched.data(), {0, s.nx - 1, 0, s.ny - 1}, cobstacleBoundary(obj, obs[0], k * s.dtheta()));
    for (int j = 0; j < s.ny; ++j)
      for (int i = 0; i < s.nx; ++i) {
        if (touched[size_t(j) * s.nx + i]) continue;
        Pose2 c = s.cellCentre({i, j, k});
        // Skip cells the eroded workspace rectangle cuts (their corners disagree on leaving the table).
        int offTable = 0;
        for (int cx = -1; cx <= 1; cx += 2)
          for (int cy = -1; cy <= 1; cy += 2)
            offTable += poseBlocked(obj, {}, s.workspace, {c.x + cx * s.dx() / 2, c.y + cy * s.dy() / 2, c.theta});
        if (offTable != 0 && offTable != 4) continue;
        EXPECT_EQ(g.occupied({i, j, k}), poseBlocked(obj, obs, s.workspace, c)) << i << " " << j << " " << k;
        ++compared;
      }
  }
  EXPECT_GT(compared, 8000);
}

TEST(CSpace, ProgressIsToldPerSliceAndACancelThrowsBeforeTheNextSlice) {
  GridSpec s{16, 16, 10, {0, 0, 1, 1}};
  CancelToken stop = CancelToken::flag();
  std::vector<int> told;
  auto stopAfterThree = [&](int done, int total) {
    EXPECT_EQ(total, 10);
    told.push_back(done);
    if (done == 3) stop.cancel();
  };
  EXPECT_THROW(buildOccupancy(square({0, 0}, 0.1), {square({0.5, 0.5}, 0.2)}, s, stopAfterThree, stop), Cancelled);
  EXPECT_EQ(told, (std::vector<int>{0, 1, 2, 3}));
  told.clear();
  stop.reset();
  buildOccupancy(square({0, 0}, 0.1), {square({0.5, 0.5}, 0.2)}, s, [&](int done, int) { told.push_back(done); }, stop);
  EXPECT_EQ(told.size(), 11u);  // 0 … 9, then 10 at the end
}

TEST(CSpace, ALongBuildStopsPromptlyOnADeadlineOrACancelFromAnotherThread) {
  // 720 slices among 400 obstacles: well over a second uncancelled, a few ms a slice
  const GridSpec s{64, 64, 720, {0, 0, 1, 1}};
  Polygon obj;
  for (int i = 0; i < 24; ++i) obj.outer.push_back({0.05 * std::cos(kTwoPi * i / 24), 0.05 * std::sin(kTwoPi * i / 24)});
  std::vector<Polygon> obs;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) obs.push_back(square({(i + 0.5) / 20, (j + 0.5) / 20}, 0.015));
  int slices = 0;
  auto count = [&](int done, int) { slices = done; };
  using ms = std::chrono::duration<double, std::milli>;
  auto t0 = std::chrono::steady_clock::now();
  EXPECT_THROW(buildOccupancy(obj, obs, s, count, CancelToken::after(std::chrono::milliseconds(100))), Cancelled);
  const ms first = std::chrono::steady_clock::now() - t0;
  EXPECT_LT(slices, 720);
  EXPECT_LT(first.count(), 1000.0);
  std::printf("deadline 100 ms: stopped before slice %d of 720 after %.0f ms\n", slices, first.count());

  CancelToken stop = CancelToken::flag();
  std::thread canceller([stop] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    stop.cancel();
  });
  t0 = std::chrono::steady_clock::now();
  EXPECT_THROW(buildCSpace(obj, obs, s, true, count, stop), Cancelled);
  const ms second = std::chrono::steady_clock::now() - t0;
  canceller.join();
  EXPECT_LT(slices, 720);
  EXPECT_LT(second.count(), 1000.0);
  std::printf("cancel after 100 ms: stopped before slice %d of 720 after %.0f ms\n", slices, second.count());
}

TEST(Facets, SquareAgainstSquareCountsAndMatchesTheConvolution) {
  Polygon obj = square({0, 0}, 0.2);
  std::vector<Polygon> obs{Polygon{{{0.3, 0.3}, {0.6, 0.35}, {0.5, 0.6}}, {}}};
  std::vector<Facet> f = computeFacets(obj, obs);
  // Every edge–vertex pair of convex polygons is valid over exactly one interval.
  EXPECT_EQ(f.size(), size_t(4 * 3 + 3 * 4));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, kTwoPi);
  for (int s = 0; s < 50; ++s) {
    double th = u(rng);
    std::vector<Segment> conv = cobstacleBoundary(obj, obs[0], th);
    int valid = 0;
    for (const Facet& x : f) {
      double t = th < x.theta0 ? th + kTwoPi : th;
      if (t > x.theta1) continue;
      ++valid;
      Segment seg = facetSegment(obj, obs, x, th);
      bool found = false;
      for (const Segment& c : conv) found = found || (norm(c.a - seg.a) < 1e-12 && norm(c.b - seg.b) < 1e-12);
      EXPECT_TRUE(found);
    }
    EXPECT_EQ(valid, int(conv.size()));  // 7 contact surfaces at a generic angle
  }
  FacetMesh mesh = facetMesh(obj, obs, f, 0.1);
  EXPECT_FALSE(mesh.triangles.empty());
  for (const auto& v : mesh.vertices) {
    EXPECT_GE(v[2], 0);
    EXPECT_LE(v[2], kTwoPi + 1e-12);
  }
  for (const auto& t : mesh.triangles)
    for (int idx : t) EXPECT_LT(size_t(idx), mesh.vertices.size());
}

TEST(Facets, CoarseSlicesReportMissedFacets) {
  // An obstacle with a nearly straight vertex (3° turn): its facets span 3° of θ.
  Polygon obs{{{0, 0}, {1, 0}, {2, std::tan(degToRad(3))}, {2, 1}, {0, 1}}, {}};
  Polygon obj = square({0, 0}, 0.2);
  std::vector<Facet> f = computeFacets(obj, {obs});
  std::vector<int> coarse = missedFacets(f, 10);  // 36° between slices
  EXPECT_FALSE(coarse.empty());
  for (int i : coarse) {
    EXPECT_LT(f[size_t(i)].theta1 - f[size_t(i)].theta0, kTwoPi / 10);
    for (int k = 0; k <= 10; ++k) {
      double a = k * kTwoPi / 10;
      EXPECT_FALSE(a >= f[size_t(i)].theta0 && a <= f[size_t(i)].theta1);
    }
  }
  EXPECT_TRUE(missedFacets(f, 360).empty());  // 1° slices catch every facet
  CSpaceBuild b = buildCSpace(obj, {translated(obs, {0.2, 0.2})}, GridSpec{16, 16, 10, {0, 0, 3, 3}});
  EXPECT_FALSE(b.missed_facets.empty());
  EXPECT_EQ(b.facets.size(), f.size());
  EXPECT_GE(b.build_ms, 0);
}
