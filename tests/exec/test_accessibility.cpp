// The accessibility relation of Fig. 4-33 (core/exec/accessibility.h) and its use by the
// improvement loop to choose the cells it marks.
#include "core/exec/accessibility.h"
#include "scene_rig.h"

#include <gtest/gtest.h>

#include <cstdio>

using namespace lcnp;
using namespace lcnp::testing;

TEST(Accessibility, OpenSpaceNeighboursAreReachedWithinTenPushes) {
  SceneRig r = makeSceneRig("gap", "square-through-gap", GridSpec{64, 64, 36});
  // The start cell is in open space: try all its free 6-neighbours.
  const Cell c = *r.grid->spec.cellOf(r.task.start);
  AccessOptions o;
  AccessReport a = neighbourAccess(*r.grid, *r.library, r.world, {c}, r.params, o);
  std::printf("open space: %d of %zu neighbours accessible (%s)\n", a.accessible, a.pairs.size(), toJson(a).dump().c_str());
  ASSERT_EQ(a.pairs.size(), 6u);
  EXPECT_GE(a.fraction(), 0.5);
  for (const CellAccess& p : a.pairs) {
    EXPECT_EQ(p.trials, o.trials);
    EXPECT_GE(p.dir, 0);
    EXPECT_LE(p.within, p.reached);
    if (p.reached) EXPECT_LE(p.mean_pushes, o.max_pushes);
  }
  // No pushes allowed: no neighbour is reached.
  o.max_pushes = 0;
  AccessReport none = neighbourAccess(*r.grid, *r.library, r.world, {c}, r.params, o);
  EXPECT_EQ(none.accessible, 0);
  EXPECT_EQ(none.inaccessibleCells().size(), 1u);
}

TEST(Accessibility, ImproveMarksOnlyTheInaccessibleTroubleCells) {
  SceneRig r = makeSceneRig("gap", "tri-through-gap", GridSpec{96, 96, 36});  // trouble in the gap (test_improve)
  ImproveOptions plain;
  plain.rounds = 1;
  plain.seeds = 4;
  ImproveOptions access = plain;
  access.accessibility = true;
  access.access.trials = 2;
  ImproveReport a = improvePath(r.inputs(), plain, {});
  ImproveReport b = improvePath(r.inputs(), access, {});
  ASSERT_FALSE(a.rounds.empty());
  ASSERT_FALSE(b.rounds.empty());
  EXPECT_EQ(a.rounds[0].trouble_segments, b.rounds[0].trouble_segments);  // round 0 is the same verification
  ASSERT_FALSE(b.rounds[0].trouble_segments.empty()) << "the tri through the gap should have trouble";
  EXPECT_TRUE(b.rounds[0].access_checked);
  EXPECT_GT(b.rounds[0].access_pairs, 0);
  // The accessibility marks are a subset of the plain ones (the same rule on fewer cells).
  int plain_marked = 0, access_marked = 0;
  for (size_t i = 0; i < a.marks.size(); ++i) {
    plain_marked += a.marks[i] != kMarkNone;
    access_marked += b.marks[i] != kMarkNone;
  }
  std::printf("round 0: %d pairs, %d accessible; marked %d vs %d cells\n", b.rounds[0].access_pairs,
              b.rounds[0].access_accessible, access_marked, plain_marked);
  EXPECT_LE(access_marked, plain_marked);
  if (b.rounds[0].access_accessible == b.rounds[0].access_pairs) EXPECT_EQ(access_marked, 0);
  if (b.rounds[0].access_accessible < b.rounds[0].access_pairs) EXPECT_GT(access_marked, 0);
}
