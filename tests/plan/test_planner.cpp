#include "core/plan/planner.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <thread>

using namespace lcnp;

namespace {
GridSpec spec(int nx, int ny, int nt) { return GridSpec{nx, ny, nt, {0, 0, 1, 1}}; }
Pose2 centre(const GridSpec& s, Cell c) { return s.cellCentre(c); }
int stepsOf(const PlannedPath& p) { return int(p.cells.size()) - 1; }
void expectConnected(const GridSpec& s, const PlannedPath& p, const OccupancyGrid& g) {
  for (size_t n = 0; n < p.cells.size(); ++n) {
    EXPECT_FALSE(g.occupied(p.cells[n]));
    if (n) { EXPECT_GE(neighbourDirection(s, p.cells[n - 1], p.cells[n]), 0); }
  }
}
} // namespace

TEST(Planner, BfsIsOptimalInStepsOnFreeGrid) {
  GridSpec s = spec(20, 20, 12);
  OccupancyGrid g(s);
  Cell a{2, 3, 1}, b{15, 9, 10};
  for (SearchKind kind : {SearchKind::BreadthFirst, SearchKind::BestFirst}) {
    PlanOptions o;
    o.kind = kind;
    PlannedPath p = planPath(g, centre(s, a), centre(s, b), o);
    ASSERT_TRUE(p.found) << p.reason;
    // Manhattan distance with θ wrapping the short way (10 → 1 is 3 steps down through 0).
    EXPECT_EQ(stepsOf(p), 13 + 6 + 3) << searchKindName(kind);
    expectConnected(s, p, g);
    EXPECT_EQ(p.cells.front(), a);
    EXPECT_EQ(p.cells.back(), b);
  }
}

TEST(Planner, BfsGoesAroundAWallWithFewestSteps) {
  GridSpec s = spec(10, 10, 1);
  OccupancyGrid g(s);
  for (int j = 0; j < 8; ++j) g.set({5, j, 0}, true);  // wall x=5, open at j = 8, 9
  PlannedPath p = planPath(g, centre(s, {2, 0, 0}), centre(s, {8, 0, 0}));
  ASSERT_TRUE(p.found);
  EXPECT_EQ(stepsOf(p), 8 + 6 + 8);  // up to j = 8, across, down
  expectConnected(s, p, g);
  // Long segments: up, across, down (three directions).
  EXPECT_EQ(p.segments.size(), 3u);
  EXPECT_EQ(p.waypoints.size(), 4u);
}

TEST(Planner, ReportsNoPathClearly) {
  GridSpec s = spec(10, 10, 4);
  OccupancyGrid g(s);
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 10; ++j) g.set({5, j, k}, true);
  for (SearchKind kind : {SearchKind::BreadthFirst, SearchKind::BestFirst}) {
    PlanOptions o;
    o.kind = kind;
    PlannedPath p = planPath(g, centre(s, {1, 1, 0}), centre(s, {8, 8, 2}), o);
    EXPECT_FALSE(p.found);
    EXPECT_NE(p.reason.find("no free path"), std::string::npos) << p.reason;
    EXPECT_TRUE(p.cells.empty());
  }
  PlannedPath off = planPath(g, {-1, 0.5, 0}, centre(s, {8, 8, 2}));
  EXPECT_FALSE(off.found);
  EXPECT_NE(off.reason.find("outside"), std::string::npos);
}

TEST(Planner, ThetaWrapsAround) {
  GridSpec s = spec(4, 4, 12);
  OccupancyGrid g(s);
  // Block slices 3..8 so turning "up" from 1 to 11 is impossible: the path must go 1→0→11.
  for (int k = 3; k <= 8; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 4; ++i) g.set({i, j, k}, true);
  for (SearchKind kind : {SearchKind::BreadthFirst, SearchKind::BestFirst}) {
    PlanOptions o;
    o.kind = kind;
    PlannedPath p = planPath(g, centre(s, {1, 1, 1}), centre(s, {1, 1, 11}), o);
    ASSERT_TRUE(p.found);
    EXPECT_EQ(stepsOf(p), 2);
    ASSERT_EQ(p.segments.size(), 1u);
    EXPECT_EQ(p.segments[0].dir, 5);  // −θ
    EXPECT_EQ(p.cells[1].k, 0);
  }
}

TEST(Planner, OccupiedStartSnapsToNearestFreeCell) {
  GridSpec s = spec(10, 10, 1);
  OccupancyGrid g(s);
  g.set({3, 3, 0}, true);
  PlannedPath p = planPath(g, centre(s, {3, 3, 0}), centre(s, {7, 7, 0}));
  ASSERT_TRUE(p.found);
  EXPECT_TRUE(p.start_snapped);
  EXPECT_FALSE(g.occupied(p.start_cell));
  EXPECT_NEAR(p.waypoints.front().x, centre(s, {3, 3, 0}).x, 1e-12);  // x_0 is still the start pose
}

TEST(Planner, GrayCellsAvoidedUnlessNeeded) {
  GridSpec s = spec(10, 10, 1);
  OccupancyGrid g(s);
  std::vector<uint8_t> marks(s.cellCount(), kMarkNone);
  // Straight line j = 5 from i = 1 to 8; gray block in the middle of it.
  for (int j = 4; j <= 6; ++j) marks[s.index({5, j, 0})] = kMarkGray;
  for (SearchKind kind : {SearchKind::BreadthFirst, SearchKind::BestFirst}) {
    PlanOptions o;
    o.kind = kind;
    o.marks = &marks;
    PlannedPath p = planPath(g, centre(s, {1, 5, 0}), centre(s, {8, 5, 0}), o);
    ASSERT_TRUE(p.found);
    EXPECT_FALSE(p.used_gray);
    for (Cell c : p.cells) EXPECT_NE(marks[s.index(c)], kMarkGray);
    EXPECT_EQ(stepsOf(p), 7 + 4);  // detour around the 3-cell gray column
  }
  // Now make the gray column span the whole grid: the only way is through gray.
  for (int j = 0; j < 10; ++j) marks[s.index({5, j, 0})] = kMarkGray;
  PlanOptions o;
  o.marks = &marks;
  PlannedPath p = planPath(g, centre(s, {1, 5, 0}), centre(s, {8, 5, 0}), o);
  ASSERT_TRUE(p.found);
  EXPECT_TRUE(p.used_gray);
  EXPECT_EQ(stepsOf(p), 7);
}

TEST(Planner, PreferredCellsPulledInByBestFirst) {
  GridSpec s = spec(9, 9, 1);
  OccupancyGrid g(s);
  std::vector<uint8_t> marks(s.cellCount(), kMarkNone);
  // A preferred corridor along j = 8 (the long way round a block).
  for (int i = 0; i < 9; ++i) marks[s.index({i, 8, 0})] = kMarkPreferred;
  for (int j = 0; j < 9; ++j) marks[s.index({0, j, 0})] = kMarkPreferred, marks[s.index({8, j, 0})] = kMarkPreferred;
  PlanOptions o;
  o.kind = SearchKind::BestFirst;
  o.marks = &marks;
  o.preferred_cost = 0.1;
  PlannedPath p = planPath(g, centre(s, {0, 0, 0}), centre(s, {8, 0, 0}), o);
  ASSERT_TRUE(p.found);
  int pref = 0;
  for (Cell c : p.cells) pref += marks[s.index(c)] == kMarkPreferred;
  EXPECT_EQ(pref, int(p.cells.size()));  // 24 cheap steps beat 8 full ones
}

TEST(Planner, MergeKeepsOneDirectionPerSegment) {
  GridSpec s = spec(10, 10, 6);
  std::vector<Cell> cells{{1, 1, 0}, {2, 1, 0}, {3, 1, 0}, {3, 1, 5}, {3, 1, 4}, {3, 2, 4}};
  auto segs = mergeSegments(s, cells);
  ASSERT_EQ(segs.size(), 3u);
  EXPECT_EQ(segs[0].dir, 0);
  EXPECT_EQ(segs[0].steps, 2);
  EXPECT_EQ(segs[1].dir, 5);
  EXPECT_EQ(segs[1].steps, 2);
  EXPECT_EQ(segs[2].dir, 2);
}

namespace {
// A wall across x = nx/2 leaves the goal unreachable: an uncancelled search expands the start's half.
OccupancyGrid walledGrid(int n, int nt) {
  OccupancyGrid g(spec(n, n, nt));
  for (int j = 0; j < n; ++j)
    for (int k = 0; k < nt; ++k) g.set({n / 2, j, k}, true);
  return g;
}
PlannedPath searchAcrossTheWall(const OccupancyGrid& g, const CancelToken& cancel, SearchKind kind) {
  PlanOptions o;
  o.kind = kind;
  o.cancel = cancel;
  const int n = g.spec.nx;
  return planPath(g, centre(g.spec, {1, 1, 0}), centre(g.spec, {n - 2, n - 2, g.spec.nt / 2}), o);
}
} // namespace

TEST(Planner, CancelledOrPastItsDeadlineTheSearchStopsAtItsFirstPoll) {
  const OccupancyGrid g = walledGrid(64, 32);
  for (SearchKind kind : {SearchKind::BreadthFirst, SearchKind::BestFirst}) {
    const PlannedPath full = searchAcrossTheWall(g, {}, kind);
    EXPECT_FALSE(full.found);
    EXPECT_NE(full.reason, "cancelled");
    EXPECT_GT(full.expanded, 60000u);  // about half of the 131072 cells
    CancelToken cancelled = CancelToken::flag();
    cancelled.cancel();
    for (const CancelToken& t : {cancelled, CancelToken::deadline(CancelToken::Clock::now()),
                                 CancelToken() || cancelled}) {
      const PlannedPath p = searchAcrossTheWall(g, t, kind);
      EXPECT_FALSE(p.found);
      EXPECT_EQ(p.reason, "cancelled");
      EXPECT_LE(p.expanded, 4096u);  // polled every 4096 expansions
    }
  }
}

TEST(Planner, ADeadlineOrACancelFromAnotherThreadStopsALongSearchPromptly) {
  const OccupancyGrid g = walledGrid(256, 64);  // 4.2 M cells: an uncancelled search takes far longer
  const size_t half = g.spec.cellCount() / 2;
  auto t0 = std::chrono::steady_clock::now();
  PlannedPath p = searchAcrossTheWall(g, CancelToken::after(std::chrono::milliseconds(2)), SearchKind::BreadthFirst);
  EXPECT_EQ(p.reason, "cancelled");
  EXPECT_LT(p.expanded, half);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(2));

  CancelToken stop = CancelToken::flag();
  std::thread canceller([stop] {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    stop.cancel();
  });
  t0 = std::chrono::steady_clock::now();
  p = searchAcrossTheWall(g, stop, SearchKind::BestFirst);
  canceller.join();
  EXPECT_EQ(p.reason, "cancelled");
  EXPECT_LT(p.expanded, half);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(2));
}

TEST(Planner, PlaceOnPathFindsTheNearestCellAndItsSegment) {
  GridSpec s = spec(20, 20, 12);
  OccupancyGrid g(s);
  PlannedPath p = planPath(g, centre(s, {2, 2, 0}), centre(s, {12, 8, 0}));
  ASSERT_TRUE(p.found) << p.reason;
  ASSERT_GE(p.segments.size(), 2u);
  // every path cell is found exactly, in the segment that covers it (a shared end starts the next)
  size_t first = 0;
  for (size_t seg = 0; seg < p.segments.size(); ++seg) {
    for (int n = 0; n < p.segments[seg].steps; ++n) {
      const PathPlace at = placeOnPath(p, s, p.cells[first + size_t(n)]);
      EXPECT_EQ(at.path_cell, first + size_t(n));
      EXPECT_EQ(at.distance_cells, 0);
      EXPECT_EQ(at.segment, int(seg));
    }
    first += size_t(p.segments[seg].steps);
  }
  EXPECT_TRUE(placeOnPath(p, s, p.cells.back()).at_goal);
  // off the path: θ wraps (slice 11 is one step from slice 0)
  const PathPlace off = placeOnPath(p, s, {p.cells[0].i, p.cells[0].j, 11});
  EXPECT_EQ(off.path_cell, 0u);
  EXPECT_DOUBLE_EQ(off.distance_cells, 1.0);
  EXPECT_EQ(thetaSteps(s, 1, 11), 2);
}
