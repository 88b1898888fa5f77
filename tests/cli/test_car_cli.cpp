// lcnp car: figures as JSON, human-readable output, exit code 2 on bad input.
#include "tests/cli/cli_run.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>

TEST(CarCli, JsonHasTheFiguresOfTheIssue) {
  Result r = runLcnp("car corner --json");
  ASSERT_EQ(r.code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"success", "path_length", "reversals", "plan_ms", "track_error", "k", "table_size"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_TRUE(j["success"].get<bool>());
  EXPECT_GT(j["path_length"].get<double>(), 10.0);  // the corner is about 25 m of road
  EXPECT_FALSE(j.contains("path"));
}

TEST(CarCli, RmaxAndPathsFlags) {
  Result r = runLcnp("car dead-end-turn --rmax 0 --json --paths");
  ASSERT_EQ(r.code, 1) << r.err;  // no path: the task failed (exit 1), the figures are still printed
  auto j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["found"].get<bool>());  // no turning around without reversing
  EXPECT_EQ(j["rmax"].get<int>(), 0);
  EXPECT_TRUE(j.contains("path"));
  Result t = runLcnp("car parallel-park");
  ASSERT_EQ(t.code, 0) << t.err;
  EXPECT_NE(t.out.find("success: yes"), std::string::npos) << t.out;
}

TEST(CarCli, BadInputExitsWithCode2) {
  EXPECT_EQ(runLcnp("car no-such-scene").code, 2);
  EXPECT_EQ(runLcnp("car corner --rmax -1").code, 2);
  EXPECT_EQ(runLcnp("car corner --kmax 9").code, 2);
  EXPECT_EQ(runLcnp("car corner --bogus").code, 2);
  const std::string bad = scratch() + "/bad-car.json";
  std::ofstream(bad) << R"({"format": "lcnp-car-scene/1", "name": "x", "workspace": [0, 0, 10, 10],
    "car": {"length": 4, "width": 1.8, "wheelbase": 2.5, "phi_max_deg": 35},
    "start": {"x": 0, "y": 5, "theta_deg": 0}, "goal": {"x": 5, "y": 5, "theta_deg": 0}})";
  Result r = runLcnp("car " + quote(bad));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("/start"), std::string::npos) << r.err;
}
