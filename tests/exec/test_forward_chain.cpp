// Forward chaining with a simulator-based ExpandAndCheck (§3.3.1), and the thesis's claim about it in
// the pushing domain (§4.2.7): using the local controllers to generate successive states buys no
// additional power — the path it finds is followed no better than the planner's own.
#include "core/exec/forward_chain.h"
#include "scene_rig.h"

#include <gtest/gtest.h>

#include <cstdio>

using namespace lcnp;
using namespace lcnp::testing;

TEST(ForwardChain, FindsAPathThroughAccessibleCellsNearTheNominalOne) {
  SceneRig r = makeSceneRig("gap", "square-through-gap", GridSpec{64, 64, 36});
  const PlannedPath nominal = planPath(*r.grid, r.task.start, r.task.goal);
  ASSERT_TRUE(nominal.found);
  ForwardChainOptions o;
  ForwardChainResult f = forwardChainPlan(*r.grid, *r.library, r.world, nominal, r.task.start, r.task.goal, r.params, o);
  std::printf("forward chaining: %s; nominal %zu cells\n", toJson(f).dump().c_str(), nominal.cells.size());
  ASSERT_TRUE(f.path.found) << f.path.reason;
  EXPECT_GT(f.checks, 0u);
  EXPECT_EQ(f.path.cells.front(), nominal.cells.front());
  EXPECT_EQ(f.path.cells.back(), nominal.cells.back());
  for (size_t i = 1; i < f.path.cells.size(); ++i) {  // 6-neighbours in sequence, all free
    EXPECT_FALSE(r.grid->occupied(f.path.cells[i]));
    int steps = 0;
    for (int d = 0; d < 6; ++d) steps += r.grid->spec.neighbour(f.path.cells[i - 1], d) == f.path.cells[i];
    EXPECT_EQ(steps, 1);
  }
  EXPECT_GE(f.pushes, double(f.path.cells.size() - 1));  // every step cost at least one push
  // T = 0: no neighbour is ever reached, so nothing is added and the search fails.
  o.access.max_pushes = 0;
  ForwardChainResult none = forwardChainPlan(*r.grid, *r.library, r.world, nominal, r.task.start, r.task.goal, r.params, o);
  EXPECT_FALSE(none.path.found);
  EXPECT_GT(none.pruned, 0);
}

TEST(ForwardChain, ThesisClaimStatefulExpansionBuysNoPowerInPushing) {
  SceneRig r = makeSceneRig("gap", "square-through-gap", GridSpec{64, 64, 36});
  const PlannedPath nominal = planPath(*r.grid, r.task.start, r.task.goal);
  ForwardChainResult f = forwardChainPlan(*r.grid, *r.library, r.world, nominal, r.task.start, r.task.goal, r.params, {});
  ASSERT_TRUE(f.path.found) << f.path.reason;
  VerifyOptions vo;
  vo.seeds = 6;
  const VerifyReport a = verifyPath(r.verifyInputs(), nominal, nullptr, vo);
  const VerifyReport b = verifyPath(r.verifyInputs(), f.path, nullptr, vo);
  std::printf("planner's path: success %.2f, %.1f pushes; forward-chained: success %.2f, %.1f pushes\n", a.success_rate,
              a.mean_pushes, b.success_rate, b.mean_pushes);
  EXPECT_GE(a.success_rate, b.success_rate - 1.0 / vo.seeds);  // no run gained beyond one seed's noise
}
