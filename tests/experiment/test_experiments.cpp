// Each thesis experiment in its reduced (quick) mode: it runs, writes its plots, and its figures show
// the thesis's qualitative claim.
#include "core/experiment/experiment.h"
#include "core/scene/scene.h"
#include "tests/experiment/quick_run.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

using namespace lcnp;
using nlohmann::json;

namespace {
ExperimentResult runQuick(const std::string& name, const std::string& profile = "default") {
  return lcnp::testing::runQuickChecked(name, profile);
}
} // namespace

TEST(ExperimentRegistry, EveryExperimentRegisteredOnce) {
  const auto& list = experiments();
  ASSERT_GE(list.size(), 6u);  // the six of issue #5 and the mechanisms of #16
  std::set<std::string> names;
  for (const Experiment& e : list) {
    EXPECT_TRUE(names.insert(e.name).second) << e.name;
    EXPECT_FALSE(e.thesis.empty());
    EXPECT_FALSE(e.claim.empty());
    EXPECT_EQ(findExperiment(e.name), &e);
  }
  EXPECT_EQ(findExperiment("nope"), nullptr);
}

TEST(Experiment, FreeSpaceControllerReachesTheOrigin) {
  ExperimentResult r = runQuick("free-space");
  ASSERT_GE(r.figures["total"].get<int>(), 4);  // both starts, ≥ 2 seeds
  EXPECT_EQ(r.figures["successes"], r.figures["total"]);
  for (const json& run : r.figures["runs"]) {
    EXPECT_EQ(run["contexts"].get<int>(), 1) << "the free-space controller alone";
    EXPECT_LT(run["pusher_distance_m"].get<double>(), 6.0);  // straight line 0.57 m; not wildly more
  }
}

TEST(Experiment, SamplingChoosesKAndLAndFewerPushesWithMoreSamples) {
  ExperimentResult r = runQuick("sampling");
  ASSERT_TRUE(r.figures.contains("chosen"));
  const json& c = r.figures["chosen"];
  EXPECT_EQ(c["table_size"].get<int>(), 6 * c["k"].get<int>() * c["l"].get<int>());  // the L has 6 edges
  double coarse = 0, fine = 0;
  for (const json& g : r.figures["grid"]) {
    if (g["k"] == 1 && g["l"] == 1) coarse = g["mean_pushes"];
    if (g["k"] == 4 && g["l"] == 5) fine = g["mean_pushes"];
    if (g["k"] == 4 && g["l"] == 5) EXPECT_EQ(g["table_size"].get<int>(), 120);  // the thesis's |A|
  }
  EXPECT_LT(fine, coarse) << "more points and directions: fewer pushes (Fig. 4-12)";
  EXPECT_GT(c["k"].get<int>() * c["l"].get<int>(), 1) << "the sparsest sampling is not good enough";
}

TEST(Experiment, LcnpBeatsTheFreeSpaceControllerNearObstacles) {
  ExperimentResult r = runQuick("lcnp-vs-free-space");
  const json& a = r.figures["methods"]["lcnp"];
  const json& b = r.figures["methods"]["free_space"];
  EXPECT_EQ(a["runs"], b["runs"]);
  EXPECT_EQ(a["successes"], a["runs"]);
  EXPECT_GE(a["success_rate"].get<double>(), b["success_rate"].get<double>());
  EXPECT_LT(a["mean_pushes"].get<double>(), b["mean_pushes"].get<double>());
  EXPECT_LE(a["stuck"].get<int>() + a["limit_cycles"].get<int>(), b["stuck"].get<int>() + b["limit_cycles"].get<int>());
}

// §4.2.5 under the thesis's own protocol: the free-space controller alone fails obstacle tasks that
// LCNP solves, and chatters (pushes that do not move the object) far more.
TEST(Experiment, UnderTheThesisProtocolOnlyLcnpSolvesTheObstacleTasks) {
  ExperimentResult r = runQuick("lcnp-vs-free-space", "thesis");
  const json& a = r.figures["methods"]["lcnp"];
  const json& b = r.figures["methods"]["free_space"];
  EXPECT_EQ(a["runs"], b["runs"]);
  EXPECT_GT(a["successes"].get<int>(), b["successes"].get<int>());
  EXPECT_GE(a["success_rate"].get<double>(), 0.85);
  EXPECT_LT(a["idle_pushes"].get<int>() * 3, b["idle_pushes"].get<int>() * 2) << "free space chatters more";
  // LCNP, free space, LCNP without replanning, the geometric rule, behaviours; then one row per label met.
  ASSERT_TRUE(r.figures["labels"].is_object());
  EXPECT_EQ(r.rows.size(), 5u + r.figures["labels"].size());
  for (const auto& [label, by] : r.figures["labels"].items()) {
    EXPECT_TRUE(isTaskLabel(label)) << label;
    EXPECT_EQ(by["lcnp"]["runs"], by["free_space"]["runs"]) << label;
  }
  EXPECT_EQ(r.figures["methods"]["geometric"]["runs"], a["runs"]);
  EXPECT_EQ(r.figures["methods"]["behaviours"]["runs"], a["runs"]);
  for (const ThesisRow& row : r.rows) EXPECT_FALSE(row.ours.empty() || row.thesis.empty());
}

TEST(Experiment, NewContextsFlattenAfterAFewWalls) {
  ExperimentResult r = runQuick("new-contexts");
  std::vector<double> n = r.figures["mean_new_contexts"];
  ASSERT_GE(n.size(), 6u);
  EXPECT_GE(n[0], 3.0) << "the first wall meets many new contexts";
  const double later = r.figures["mean_new_after_wall_3"];
  EXPECT_LE(later * 3, n[0]) << "walls 4+ meet few new ones";
  EXPECT_LE(n.back(), 1.0) << "the last wall meets about none";
  std::vector<int> cum = r.figures["controllers_trial1"];
  for (size_t i = 1; i < cum.size(); ++i) EXPECT_GE(cum[i], cum[i - 1]);  // the library only grows
}

TEST(Experiment, PathImprovementMarksTroubleAndKeepsTheBestRound) {
  ExperimentResult r = runQuick("improve");
  ASSERT_FALSE(r.figures["tasks"].empty());
  const json& t = r.figures["tasks"][0];
  const json& rounds = t["rounds"];
  ASSERT_GE(rounds.size(), 2u) << "round 0 found trouble, so the task was replanned";
  EXPECT_GT(rounds[0]["trouble_segments"].get<int>(), 0);
  EXPECT_EQ(rounds[0]["gray_cells"].get<int>(), 0);  // round 0 is the planner's own path
  EXPECT_GT(rounds[1]["gray_cells"].get<int>(), 0);  // the trouble was fed back
  // The final path is the best verified round: the highest success rate, and a later round
  // replaces round 0 only when it takes fewer pushes (significantly, see core/exec/improve.h).
  const json& f = rounds[t["final_round"].get<size_t>()];
  for (const json& x : rounds) EXPECT_GE(f["success_rate"].get<double>(), x["success_rate"].get<double>());
  if (t["final_round"].get<int>() > 0 && f["success_rate"] == rounds[0]["success_rate"])
    EXPECT_LT(f["mean_pushes"].get<double>(), rounds[0]["mean_pushes"].get<double>());
}

TEST(Experiment, PegInHoleSucceedsMostSeeds) {
  ExperimentResult r = runQuick("peg-in-hole");
  EXPECT_GE(r.figures["success_rate"].get<double>(), 0.75);
  EXPECT_GT(r.figures["pushes"]["mean"].get<double>(), 10);
  EXPECT_EQ(r.figures["runs"].size(), size_t(r.figures["seeds"].get<int>()));
  EXPECT_TRUE(r.figures["trace_run"]["success"].get<bool>());
}
