// The issue #16 commands from the outside: `lcnp point` (the chapter-1 point robot).
#include "cli_run.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

TEST(PointCli, RunsBothMethodsAndDrawsTheTraces) {
  const std::string dir = scratch() + "/point";
  std::filesystem::remove_all(dir);
  Result r = runLcnp("point --seeds 100 --out " + quote(dir) + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["lcnp"]["runs"], 100);
  EXPECT_GT(j["lcnp"]["success_rate"].get<double>(), j["plain_map"]["success_rate"].get<double>());
  EXPECT_DOUBLE_EQ(j["errors"]["position_error"].get<double>(), 8.0);
  for (const char* f : {"traces_lcnp.png", "traces_lcnp.svg", "traces_plain_map.png", "traces_plain_map.svg"})
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + f)) << f;
  // No errors at all: both reach the hole on every seed within a generous budget.
  Result clean = runLcnp("point --seeds 20 --budget 200 --position-error 0 --control-error 0 --no-context-error --json");
  ASSERT_EQ(clean.code, 0) << clean.err;
  EXPECT_EQ(nlohmann::json::parse(clean.out)["lcnp"]["successes"], 20);
  // The behaviours (§1.2.3) beside them; on Fig. 1-4b's step, with Blocked exact, Fig. 1-8's pair is
  // stuck and the set with MoveUpAndRight gets in.
  EXPECT_EQ(j["behaviours"]["runs"], 100);
  Result step = runLcnp("point --scene fig1-4b --seeds 20 --no-context-error --json");
  ASSERT_EQ(step.code, 0) << step.err;
  const nlohmann::json s = nlohmann::json::parse(step.out);
  EXPECT_EQ(s["move_down_right"]["successes"], 0);
  EXPECT_GE(s["behaviours"]["successes"].get<int>(), 19);
}

TEST(PointCli, BadInputIsExitTwo) {
  EXPECT_EQ(runLcnp("point --seeds 0").code, 2);
  EXPECT_EQ(runLcnp("point --control-error 2").code, 2);
  EXPECT_EQ(runLcnp("point extra").code, 2);
  EXPECT_EQ(runLcnp("point --scene fig1-9").code, 2);
}
