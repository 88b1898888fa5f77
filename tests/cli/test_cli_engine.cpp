// `lcnp plan` and `lcnp run` as real processes: the fields of the CLI contract, a run that reaches
// its goal, the run log, determinism for a seed, and exit code 2 on bad input.
#include "tests/cli/cli_run.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

using nlohmann::json;

TEST(CliPlan, PegInHoleHasAPathWithItsFields) {
  Result r = runLcnp("plan peg-in-hole --json");
  ASSERT_EQ(r.code, 0) << r.err;
  json j = json::parse(r.out);
  EXPECT_TRUE(j["found"].get<bool>());
  EXPECT_GT(j["cells"].get<int>(), 1);
  EXPECT_GE(j["segments"].get<int>(), 1);
  EXPECT_TRUE(j["plan_ms"].is_number());
  ASSERT_TRUE(j["waypoints"].is_array());
  EXPECT_EQ(j["waypoints"].size(), size_t(j["segments"].get<int>() + 1));
  // The path starts at the task's start pose (x, y, theta_deg) and ends at its goal, to a cell.
  const json& first = j["waypoints"].front();
  const json& last = j["waypoints"].back();
  Result t = runLcnp("tasks peg-in-hole --json");
  ASSERT_EQ(t.code, 0) << t.err;
  json task = json::parse(t.out)["tasks"][0];
  const double cell = 0.4572 / 128;
  EXPECT_NEAR(first[0].get<double>(), task["start"]["x"].get<double>(), cell);
  EXPECT_NEAR(first[1].get<double>(), task["start"]["y"].get<double>(), cell);
  EXPECT_NEAR(last[0].get<double>(), task["goal"]["x"].get<double>(), cell);
  EXPECT_NEAR(last[1].get<double>(), task["goal"]["y"].get<double>(), cell);
  EXPECT_NEAR(std::remainder(last[2].get<double>() - task["goal"]["theta_deg"].get<double>(), 360.0), 0.0, 6.0);
}

TEST(CliPlan, BestFirstAlsoFindsAPath) {
  Result r = runLcnp("plan gap --search best --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(json::parse(r.out)["found"].get<bool>());
}

TEST(CliRun, PegInHoleRunSucceedsWritesItsLogAndRepeatsForASeed) {
  const std::string log = scratch() + "/run.jsonl";
  Result r = runLcnp("run peg-in-hole --seed 3 --json --log " + quote(log));
  ASSERT_EQ(r.code, 0) << r.err;
  json j = json::parse(r.out);
  for (const char* k : {"success", "steps", "pusher_distance", "contexts_seen", "controllers_built", "replans",
                        "final_error", "wall_ms", "failure"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_TRUE(j["success"].get<bool>()) << r.out;
  EXPECT_TRUE(j["failure"].is_null());
  EXPECT_GT(j["steps"].get<int>(), 0);
  EXPECT_GT(j["pusher_distance"].get<double>(), 0.0);
  EXPECT_GE(j["controllers_built"].get<int>(), 1);

  // A header naming the profile, then one JSON record per cycle with the fields a replay needs.
  std::istringstream lines(slurp(log));
  std::string line;
  ASSERT_TRUE(std::getline(lines, line));
  EXPECT_EQ(json::parse(line)["header"], json({{"profile", "default"}, {"changes", {{"seed", 3}}}})) << line;
  EXPECT_EQ(j["profile"], "default");
  EXPECT_EQ(j["profile_changes"], json({{"seed", 3}}));
  int records = 0;
  while (std::getline(lines, line)) {
    if (line.empty()) continue;
    json rec = json::parse(line);
    for (const char* k : {"true", "sensed", "cell", "context", "controller", "outcome", "segment"})
      EXPECT_TRUE(rec.contains(k)) << k << " missing in " << line;
    ++records;
  }
  EXPECT_GE(records, j["steps"].get<int>());

  // The same seed gives the same run.
  Result again = runLcnp("run peg-in-hole --seed 3 --json");
  ASSERT_EQ(again.code, 0) << again.err;
  json k = json::parse(again.out);
  EXPECT_EQ(k["steps"], j["steps"]);
  EXPECT_EQ(k["final_error"], j["final_error"]);
  EXPECT_EQ(k["pusher_distance"], j["pusher_distance"]);
}

TEST(CliRun, BadInputExitsTwo) {
  Result r = runLcnp("run peg-in-hole --task no-such-task");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no-such-task"), std::string::npos) << r.err;
  EXPECT_EQ(runLcnp("run peg-in-hole --max-steps many").code, 2);
  EXPECT_EQ(runLcnp("plan peg-in-hole --search sideways").code, 2);
  EXPECT_EQ(runLcnp("run peg-in-hole --params '{\"k\": \"four\"}'").code, 2);
}

// Scripts can see failure: a run that does not reach its goal exits 1, a rig fault 3 (its message
// says what the arm did), and --help documents the codes.
TEST(CliRun, FailedRunExitsOneAndSaysWhy) {
  Result r = runLcnp("run peg-in-hole --seed 3 --max-steps 2 --json");
  EXPECT_EQ(r.code, 1) << r.err;
  json j = json::parse(r.out);
  EXPECT_FALSE(j["success"].get<bool>());
  EXPECT_TRUE(j["failure"].is_string());
  Result t = runLcnp("run peg-in-hole --seed 3 --max-steps 2");
  EXPECT_EQ(t.code, 1);
  EXPECT_NE(t.out.find("FAILED"), std::string::npos) << t.out;
  // several seeds: the worst outcome
  EXPECT_EQ(runLcnp("run peg-in-hole --seeds 2 --max-steps 2").code, 1);
}

TEST(CliRun, UnreachableRigExitsThreeWithTheArmsState) {
  Result r = runLcnp("run open-table --task l-translate --rig 127.0.0.1:1 --params '{\"max_steps\": 3}'");
  EXPECT_EQ(r.code, 3) << r.out << r.err;
  EXPECT_NE(r.out.find("failure: world fault: rig link down"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("cannot connect to 127.0.0.1:1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("no push"), std::string::npos) << r.out;
}

TEST(CliRun, HelpDocumentsTheExitCodes) {
  Result r = runLcnp("run --help");
  ASSERT_EQ(r.code, 0);
  for (const char* s : {"Exit codes: 0 the task succeeded", "1 the task", "2 bad input", "3 a rig fault"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s;
}
