// `lcnp improve` as a real process: the per-round figures and the final path of the CLI contract,
// the text table, and exit code 2 on bad input.
#include "tests/cli/cli_run.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

using nlohmann::json;

TEST(CliImprove, GapTaskReportsEveryRoundAndTheFinalPath) {
  Result r = runLcnp("improve gap --task bar-through-gap --rounds 1 --seeds 2 --holdout 2 --grid 64x64x36 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  json j = json::parse(r.out);
  EXPECT_EQ(j["scene"], "gap");
  EXPECT_EQ(j["task"], "bar-through-gap");
  EXPECT_EQ(j["mode"], "avoid");
  ASSERT_TRUE(j["rounds"].is_array());
  ASSERT_GE(j["rounds"].size(), 1u);
  ASSERT_LE(j["rounds"].size(), 2u);  // round 0 and at most one replan
  for (const json& x : j["rounds"]) {
    EXPECT_TRUE(x["trouble_segments"].is_array());
    EXPECT_GT(x["path_length"].get<double>(), 0.2);  // the task runs 0.25 m up through the gap
    EXPECT_GE(x["mean_pushes"].get<double>(), 1.0);
    EXPECT_GE(x["success_rate"].get<double>(), 0.0);
    EXPECT_LE(x["success_rate"].get<double>(), 1.0);
    EXPECT_EQ(x["runs"], 2);
    EXPECT_EQ(x["segments"].size() + 1, x["path"]["waypoints"].size());
    for (int t : x["trouble_segments"]) EXPECT_TRUE(x["segments"][t]["tight"].get<bool>());
  }
  EXPECT_EQ(j["rounds"][0]["gray_cells"], 0);  // the planner's own path first
  EXPECT_FALSE(j["stop_reason"].get<std::string>().empty());
  const json& fp = j["final_path"];
  EXPECT_TRUE(fp["found"].get<bool>());
  ASSERT_GE(fp["waypoints"].size(), 2u);
  EXPECT_NEAR(fp["waypoints"][0]["x"].get<double>(), 0.2286, 1e-9);  // the task's start
  EXPECT_NEAR(fp["waypoints"].back()["y"].get<double>(), 0.3556, 1e-9);  // … and goal
  EXPECT_EQ(j["holdout"]["seeds"], 2);
  EXPECT_EQ(j["holdout"]["first"]["runs"], 2);
  EXPECT_NE(r.err.find("round 0 verified"), std::string::npos);  // progress on stderr
}

TEST(CliImprove, TextTableAndBadInput) {
  Result t = runLcnp("improve gap --task square-through-gap --rounds 0 --seeds 1 --grid 64x64x36");
  ASSERT_EQ(t.code, 0) << t.err;
  EXPECT_NE(t.out.find("trouble segments"), std::string::npos);
  EXPECT_NE(t.out.find("final path from round 0"), std::string::npos);
  EXPECT_NE(t.out.find("x0"), std::string::npos);
  EXPECT_EQ(runLcnp("improve gap --task no-such-task").code, 2);
  EXPECT_EQ(runLcnp("improve gap --mode sideways").code, 2);
  EXPECT_EQ(runLcnp("improve gap --seeds 0").code, 2);
  EXPECT_EQ(runLcnp("improve gap --rounds -1").code, 2);
  EXPECT_EQ(runLcnp("improve no-such-scene").code, 2);
  Result h = runLcnp("improve --help");
  EXPECT_EQ(h.code, 0);
  EXPECT_NE(h.out.find("--mode avoid|wall|both"), std::string::npos);
}

// Ways 3 and 4 through the CLI: --way deform / multigrid, their per-round fields, and bad input.
TEST(CliImprove, DeformAndMultigridWays) {
  Result d = runLcnp("improve gap --task tri-through-gap --way deform --rounds 1 --seeds 2 --grid 96x96x36 --json");
  ASSERT_EQ(d.code, 0) << d.err;
  json j = json::parse(d.out);
  EXPECT_EQ(j["way"], "deform");
  ASSERT_GE(j["rounds"].size(), 1u);
  for (size_t i = 1; i < j["rounds"].size(); ++i) {
    ASSERT_TRUE(j["rounds"][i].contains("deformed")) << "round " << i << " says what it deformed";
    EXPECT_GT(j["rounds"][i]["deformed"].size(), 0u);
  }
  // No path on the coarse 20 × 20 × 36 grid; the multigrid finds one on the refined grid.
  Result m = runLcnp("improve gap --task tri-through-gap --way multigrid --rounds 0 --seeds 1 --grid 20x20x36 --json");
  ASSERT_EQ(m.code, 0) << m.err;
  json k = json::parse(m.out);
  EXPECT_EQ(k["way"], "multigrid");
  ASSERT_EQ(k["rounds"].size(), 1u) << k["stop_reason"];
  EXPECT_EQ(k["rounds"][0]["grid"]["nx"], 40);
  EXPECT_GT(k["rounds"][0]["refined_cells"].get<int>(), 0);
  EXPECT_EQ(k["final_grid"]["ny"], 40);
  EXPECT_TRUE(k["final_path"]["found"].get<bool>());
  Result bad = runLcnp("improve gap --way sideways");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--way"), std::string::npos);
  Result mixed = runLcnp("improve gap --way deform --mode wall");
  EXPECT_EQ(mixed.code, 2);
}
