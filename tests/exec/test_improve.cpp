// Path improvement (§4.2.7, Figs. 4-35, 4-36): the marks it gives the planner, what the planner
// does with them, the loop on library tasks with the real simulator, and the per-entry statistics
// of the controller tables (§3.3.1).
#include "core/exec/improve.h"
#include "tests/exec/scene_rig.h"

#include <gtest/gtest.h>

#include <random>

using namespace lcnp;
using namespace lcnp::testing;

namespace {

// 24 × 24 × 4 grid of 1 cm cells with a wall of C-obstacle at i = 12 that leaves a gap at the top
// (j ≥ 20), in every slice.
OccupancyGrid walled() {
  OccupancyGrid g(GridSpec{24, 24, 4, {0, 0, 0.24, 0.24}});
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 20; ++j) g.set({12, j, k}, true);
  return g;
}
Pose2 centre(const OccupancyGrid& g, Cell c) { return g.spec.cellCentre(c); }

bool contains(const std::vector<Cell>& cells, Cell c) { return std::find(cells.begin(), cells.end(), c) != cells.end(); }

} // namespace

// ---- the planner and the marks ----

TEST(PassableMarks, LetThePlannerThroughTheCObstacleOnlyWhereMarked) {
  OccupancyGrid g = walled();
  const Pose2 a = centre(g, {6, 5, 0}), b = centre(g, {18, 5, 0});
  for (SearchKind kind : {SearchKind::BreadthFirst, SearchKind::BestFirst}) {
    PlanOptions o;
    o.kind = kind;
    PlannedPath around = planPath(g, a, b, o);
    ASSERT_TRUE(around.found);
    EXPECT_GT(around.cells.size(), 13u + 28u);  // up to the gap and back down
    EXPECT_EQ(around.passable_cells, 0);
    std::vector<uint8_t> m(g.spec.cellCount(), kMarkNone);
    for (int k = 0; k < 4; ++k)
      for (int j = 4; j <= 6; ++j) m[g.spec.index({12, j, k})] = kMarkPassable;
    o.marks = &m;
    PlannedPath through = planPath(g, a, b, o);
    ASSERT_TRUE(through.found);
    EXPECT_EQ(through.cells.size(), 13u) << searchKindName(kind);  // straight across
    EXPECT_EQ(through.passable_cells, 1);
    for (Cell c : through.cells)
      if (g.occupied(c)) EXPECT_EQ(m[g.spec.index(c)], kMarkPassable);
    // A passable mark on a free cell changes nothing.
    std::vector<uint8_t> free(g.spec.cellCount(), kMarkNone);
    for (int i = 0; i < 12; ++i) free[g.spec.index({i, 5, 0})] = kMarkPassable;
    o.marks = &free;
    EXPECT_EQ(planPath(g, a, b, o).cells.size(), around.cells.size());
  }
  // Best-first weighs a passable cell at its cost: dear enough, the detour wins.
  std::vector<uint8_t> m(g.spec.cellCount(), kMarkNone);
  for (int k = 0; k < 4; ++k) m[g.spec.index({12, 5, k})] = kMarkPassable;
  PlanOptions o;
  o.kind = SearchKind::BestFirst;
  o.marks = &m;
  o.passable_cost = 100;
  PlannedPath p = planPath(g, a, b, o);
  ASSERT_TRUE(p.found);
  EXPECT_EQ(p.passable_cells, 0);
}

// Gray is a cost, not all-or-nothing: when every route crosses gray the planner takes the one
// through the fewest gray cells (here the long way round through a thin gray band rather than
// straight through a thick one), and a finite gray_cost trades gray cells against steps.
TEST(GrayCost, FewestGrayCellsWhenNoneCanBeAvoidedAndFiniteCostsTrade) {
  OccupancyGrid g(GridSpec{24, 24, 4, {0, 0, 0.24, 0.24}});
  std::vector<uint8_t> m(g.spec.cellCount(), kMarkNone);
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 24; ++j)
      for (int i = 11; i <= 13; ++i)
        if (j >= 20 ? i == 12 : true) m[g.spec.index({i, j, k})] = kMarkGray;  // 3 thick below, 1 above
  const Pose2 a = centre(g, {6, 5, 0}), b = centre(g, {18, 5, 0});
  for (SearchKind kind : {SearchKind::BreadthFirst, SearchKind::BestFirst}) {
    PlanOptions o;
    o.kind = kind;
    o.marks = &m;
    PlannedPath p = planPath(g, a, b, o);
    ASSERT_TRUE(p.found);
    EXPECT_TRUE(p.used_gray);
    EXPECT_EQ(p.gray_cells, 1) << searchKindName(kind);
    EXPECT_EQ(p.cells.size(), 13u + 2 * 15) << searchKindName(kind);  // up to j = 20 and back
    // One gray cell worth 5 steps: the straight line (2 more gray cells, 30 fewer steps) wins.
    o.gray_cost = 5;
    PlannedPath q = planPath(g, a, b, o);
    ASSERT_TRUE(q.found);
    EXPECT_EQ(q.gray_cells, 3) << searchKindName(kind);
    EXPECT_EQ(q.cells.size(), 13u) << searchKindName(kind);
  }
}

TEST(MarkTrouble, GraysFreeCellsAndOpensNearbyCObstacleCellsOnly) {
  OccupancyGrid g = walled();
  // A path up along the wall (i = 11), then right through the gap.
  PlanOptions po;
  PlannedPath p = planPath(g, centre(g, {11, 2, 0}), centre(g, {16, 21, 0}), po);
  ASSERT_TRUE(p.found);
  ASSERT_GE(p.segments.size(), 2u);
  ImproveOptions o;
  o.gray_margin = 1;
  o.near_cells = 2;
  o.near_slices = 1;
  std::vector<uint8_t> marks;
  o.mode = ImproveMode::AvoidTrouble;
  int gray = markTrouble(g, p, {0}, o, marks);
  EXPECT_GT(gray, 0);
  o.mode = ImproveMode::AllowWallContact;
  std::vector<uint8_t> wall;
  int pass = markTrouble(g, p, {0}, o, wall);
  EXPECT_GT(pass, 0);
  const std::vector<Cell> seg = segmentCells(p, 0);
  auto near = [&](Cell c, int r, int rk) {
    for (Cell s : seg) {
      int dk = std::abs(c.k - s.k);
      dk = std::min(dk, g.spec.nt - dk);
      if (std::abs(c.i - s.i) <= r && std::abs(c.j - s.j) <= r && dk <= rk) return true;
    }
    return false;
  };
  int ng = 0, np = 0;
  for (size_t idx = 0; idx < marks.size(); ++idx) {
    Cell c = g.spec.cellOfIndex(idx);
    if (marks[idx] == kMarkGray) {
      ++ng;
      EXPECT_FALSE(g.occ[idx]);
      EXPECT_TRUE(near(c, 1, 0));
    }
    EXPECT_NE(marks[idx], kMarkPassable);
    if (wall[idx] == kMarkPassable) {
      ++np;
      EXPECT_TRUE(g.occ[idx]);
      EXPECT_TRUE(near(c, 2, 1));
    }
    EXPECT_NE(wall[idx], kMarkGray);
  }
  EXPECT_EQ(ng, gray);
  EXPECT_EQ(np, pass);
  // The ends stay unmarked (a gray end would let the planner through every gray cell).
  EXPECT_EQ(marks[g.spec.index(p.start_cell)], kMarkNone);
  // gray_slices widens the marks in θ (wrapping); −1 takes every slice at those x–y cells.
  for (int gs : {1, -1}) {
    ImproveOptions w = o;
    w.mode = ImproveMode::AvoidTrouble;
    w.gray_slices = gs;
    std::vector<uint8_t> wide;
    EXPECT_GT(markTrouble(g, p, {0}, w, wide), gray);
    for (size_t idx = 0; idx < wide.size(); ++idx) {
      Cell c = g.spec.cellOfIndex(idx);
      if (marks[idx] == kMarkGray) EXPECT_EQ(wide[idx], kMarkGray);  // a superset of the plain marks
      if (wide[idx] != kMarkGray) continue;
      Cell flat{c.i, c.j, p.start_cell.k};  // the segment's slice (it does not turn)
      if (gs < 0) EXPECT_TRUE(near(flat, 1, 0));
      else EXPECT_TRUE(near(c, 1, 1));
    }
  }
  // Marking again adds nothing: the loop's fixed point.
  o.mode = ImproveMode::AvoidTrouble;
  EXPECT_EQ(markTrouble(g, p, {0}, o, marks), 0);
}

// ---- per-entry statistics (§3.3.1, last paragraph) ----

TEST(EntryStatistics, ChooseAmongActionsGivingTheSameMotion) {
  for (size_t extra : {0, 200}) {  // a linear scan, then a k-d tree
    ForwardTable t(0.05, 100);
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(-0.02, 0.02);
    for (size_t n = 0; n < extra; ++n) t.add(int(n), {u(rng), u(rng) + 0.05, u(rng)});  // far from the query
    const int a = int(t.size()), b = a + 1, c = a + 2;
    t.add(7, {0.01, 0.0, 0.0});
    t.add(8, {0.01, 0.0, 0.0});  // another action with the same differential motion
    t.add(9, {0.008, 0.002, 0.0});
    t.finalize();
    ASSERT_EQ(t.usesKdTree(), extra > 0);
    const Pose2 want{0.01, 0.0, 0.0};
    const InversionMetric m = InversionMetric::Euclidean;
    EXPECT_EQ(t.nearest(want, m), a);  // no statistics: the first of the two, as before
    // Entry a keeps failing at run time, b succeeded: b now wins the tie.
    for (int n = 0; n < 3; ++n) t.recordOutcome(a, false);
    t.recordOutcome(b, true);
    EXPECT_EQ(t.nearest(want, m), b);
    EXPECT_EQ(t.nearestLinear(want, m), b);
    EXPECT_EQ(t.select(want, m).entry, b);
    // The statistics never trade away motion: c moves differently and stays unchosen however good.
    for (int n = 0; n < 10; ++n) t.recordOutcome(c, true);
    EXPECT_EQ(t.nearest(want, m), b);
    // Switched off, the nearest (first) entry is chosen again.
    SelectionFilter off;
    off.same_motion = -1;
    EXPECT_EQ(t.nearestLinear(want, m, off), a);
  }
}
// ---- the loop on library tasks (real C-space, simulator and error models) ----

namespace {
std::vector<Cell> troubleCells(const ImproveRound& r) {
  std::vector<Cell> out;
  for (int t : r.trouble_segments)
    for (Cell c : segmentCells(r.path, size_t(t))) out.push_back(c);
  return out;
}
} // namespace

// Way 1 (collisions are bad): after a round with trouble, the next plan keeps off the gray cells —
// none of its cells is gray unless the planner says no path avoided them.
TEST(Improve, AvoidModeMovesThePathOffTheTroubleCells) {
  SceneRig r = makeSceneRig("gap", "tri-through-gap", GridSpec{96, 96, 36});
  ImproveOptions o;
  o.mode = ImproveMode::AvoidTrouble;
  o.rounds = 1;
  o.seeds = 4;
  ImproveReport rep = improvePath(r.inputs(), o);
  ASSERT_FALSE(rep.rounds.empty());
  ASSERT_FALSE(rep.rounds[0].trouble_segments.empty()) << "the tri through the gap should have trouble";
  ASSERT_EQ(rep.rounds.size(), 2u) << rep.stop_reason;
  const ImproveRound& next = rep.rounds[1];
  EXPECT_GT(next.gray_cells, 0);
  EXPECT_EQ(next.passable_cells, 0);
  EXPECT_NE(next.path.cells, rep.rounds[0].path.cells);
  ASSERT_FALSE(next.used_gray);
  for (Cell c : next.path.cells) EXPECT_NE(next.marks[r.grid->spec.index(c)], kMarkGray);
  // In particular it leaves the trouble segments' inner cells (their ends may be the task's own).
  std::vector<Cell> bad = troubleCells(rep.rounds[0]);
  int shared = 0;
  for (Cell c : next.path.cells)
    if (contains(bad, c) && c != next.path.start_cell && c != next.path.goal_cell) ++shared;
  EXPECT_EQ(shared, 0);
}

// Way 2 (collisions are good): the next plan goes through C-obstacle cells the marks opened, and
// each of them lies on the C-obstacle's boundary (a free 6-neighbour): the object slides along the
// wall there instead of keeping clear of it. The engine runs such a path.
TEST(Improve, WallModeUsesPassableCObstacleCellsAlongTheWall) {
  SceneRig r = makeSceneRig("gap", "bar-through-gap", GridSpec{128, 128, 60});
  ImproveOptions o;
  o.mode = ImproveMode::AllowWallContact;
  o.rounds = 1;
  o.seeds = 4;
  ImproveReport rep = improvePath(r.inputs(), o);
  ASSERT_FALSE(rep.rounds.empty());
  ASSERT_FALSE(rep.rounds[0].trouble_segments.empty());
  ASSERT_EQ(rep.rounds.size(), 2u) << rep.stop_reason;
  const ImproveRound& next = rep.rounds[1];
  EXPECT_GT(next.passable_cells, 0);
  EXPECT_EQ(next.gray_cells, 0);
  EXPECT_GT(next.path.passable_cells, 0);
  const GridSpec& sp = r.grid->spec;
  for (Cell c : next.path.cells) {
    if (!r.grid->occupied(c)) continue;
    EXPECT_EQ(next.marks[sp.index(c)], kMarkPassable);
    bool boundary = false;
    for (int d = 0; d < 6; ++d) boundary |= !r.grid->occupied(sp.neighbour(c, d));
    EXPECT_TRUE(boundary);
  }
  EXPECT_GT(next.success_rate, 0.0);
  EXPECT_EQ(next.verify.runs, 4);
}

// The target of §4.2.7 on a task whose first path has trouble: the final path, checked on fresh
// seeds it was not chosen on, succeeds at least as often and takes fewer pushes.
TEST(Improve, FinalPathIsNoWorseOnFreshSeedsAndCutsPushes) {
  SceneRig r = makeSceneRig("gap", "bar-through-gap", GridSpec{128, 128, 60});
  ImproveOptions o;
  o.rounds = 3;
  o.seeds = 12;
  o.holdout_seeds = 24;
  ImproveReport rep = improvePath(r.inputs(), o);
  ASSERT_FALSE(rep.rounds.empty());
  ASSERT_FALSE(rep.rounds[0].trouble_segments.empty());
  std::printf("rounds %zu, final %d (%s); held out: first %.2f / %.1f pushes, final %.2f / %.1f pushes\n",
              rep.rounds.size(), rep.final_round, rep.stop_reason.c_str(), rep.holdout.first.success_rate,
              rep.holdout.first.mean_pushes, rep.holdout.final.success_rate, rep.holdout.final.mean_pushes);
  EXPECT_GT(rep.final_round, 0);
  // On the rounds' own seeds the final round is never worse than round 0 (that is how it is chosen) …
  const ImproveRound& fin = rep.rounds[size_t(rep.final_round)];
  EXPECT_GE(fin.success_rate, rep.rounds[0].success_rate);
  // … and on fresh seeds it holds up.
  EXPECT_EQ(rep.holdout.seeds, 24);
  EXPECT_GE(rep.holdout.final.success_rate, rep.holdout.first.success_rate);
  EXPECT_LT(rep.holdout.final.mean_pushes, rep.holdout.first.mean_pushes);
}

TEST(Improve, StopsAtOnceWithoutTroubleAndWhenCancelled) {
  SceneRig r = makeSceneRig("open-table", "l-translate", GridSpec{64, 64, 36});
  ImproveOptions o;
  o.seeds = 3;
  o.rule.clearance_fraction = 0;  // judge by completion and time only
  o.rule.pushes_factor = 0;
  ImproveReport rep = improvePath(r.inputs(), o);
  ASSERT_FALSE(rep.rounds.empty());
  // Open table: every seed completes every segment, so nothing is tight and one round is all.
  for (const SegmentVerdict& v : rep.rounds[0].segments) EXPECT_EQ(v.completion, 1.0) << v.index;
  EXPECT_EQ(rep.rounds.size(), 1u);
  EXPECT_TRUE(rep.converged);
  EXPECT_EQ(rep.stop_reason, "no trouble segments");
  EXPECT_EQ(rep.final_round, 0);
  EXPECT_EQ(rep.final_path.cells, rep.rounds[0].path.cells);
  o.cancel = CancelToken::flag();
  o.cancel.cancel();
  ImproveReport c = improvePath(r.inputs(), o);
  EXPECT_TRUE(c.rounds.empty());
  EXPECT_EQ(c.stop_reason, "cancelled");
  ImproveOptions bad;
  bad.seeds = 0;
  EXPECT_THROW(improvePath(r.inputs(), bad), InputError);
}

// Fig. 4-36's end: on `detour` the short route threads two 2.4 in gaps (tight for the 2 in square
// under the error models) and a completely different route goes over the walls' open ends. Gray
// is a cost, so each round's plan keeps off every cell grayed so far and the loop (default
// options) ends on a long route; on fresh seeds it succeeds as often and takes no more pushes.
// LCNP_DETOUR_FIRST_SEED=S repeats it on other seeds (docs/path-improvement.md).
TEST(Improve, ConvergesOnACompletelyDifferentLongerRouteOverTheWalls) {
  SceneRig r = makeSceneRig("detour", "gap-or-round", GridSpec{96, 96, 36});
  ImproveOptions o;
  o.rounds = 3;
  o.seeds = 12;
  o.holdout_seeds = 12;
  if (const char* f = std::getenv("LCNP_DETOUR_FIRST_SEED")) o.first_seed = std::strtoull(f, nullptr, 10);
  ImproveReport rep = improvePath(r.inputs(), o, [](const ImproveRound& x) {
    std::printf("round %d: success %.2f, pushes %.1f, length %.3f, cells %d, gray %d, used_gray %d, trouble %zu\n",
                x.round, x.success_rate, x.mean_pushes, x.path_length, x.path_cells, x.gray_cells, int(x.used_gray),
                x.trouble_segments.size());
  });
  std::printf("final %d (%s); held out: first %.2f / %.1f pushes, final %.2f / %.1f pushes\n", rep.final_round,
              rep.stop_reason.c_str(), rep.holdout.first.success_rate, rep.holdout.first.mean_pushes,
              rep.holdout.final.success_rate, rep.holdout.final.mean_pushes);
  ASSERT_FALSE(rep.rounds.empty());
  const ImproveRound& first = rep.rounds[0];
  ASSERT_FALSE(first.trouble_segments.empty()) << "the gaps should be trouble spots";
  ASSERT_GT(rep.final_round, 0) << rep.stop_reason;
  const ImproveRound& fin = rep.rounds[size_t(rep.final_round)];
  // A completely different route: few of its x–y positions are round 0's, and it is much longer.
  const GridSpec& sp = r.grid->spec;
  std::vector<uint8_t> seen(size_t(sp.nx) * sp.ny, 0);
  for (Cell c : first.path.cells) seen[size_t(c.j) * sp.nx + c.i] = 1;
  int shared = 0;
  for (Cell c : fin.path.cells) shared += seen[size_t(c.j) * sp.nx + c.i];
  std::printf("final path: %zu cells, %d of them at round 0's x-y cells, length %.3f against %.3f\n",
              fin.path.cells.size(), shared, fin.path_length, first.path_length);
  EXPECT_LT(shared, int(fin.path.cells.size()) / 3);
  EXPECT_GT(fin.path_length, 1.1 * first.path_length);
  // No worse on fresh seeds.
  ASSERT_EQ(rep.holdout.seeds, 12);
  EXPECT_GE(rep.holdout.final.success_rate, rep.holdout.first.success_rate);
  EXPECT_LE(rep.holdout.final.mean_pushes, rep.holdout.first.mean_pushes);
}
