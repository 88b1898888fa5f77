// `lcnp push` and `lcnp replay-push` as real processes: a centred push translates, a missed push
// moves nothing, a wall stops the object and is reported, the replay prints its comparison, and bad
// input exits 2.
#include "tests/cli/cli_run.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>

using nlohmann::json;

namespace {

// A 2 in square at (0.2, 0.2) and a wall along y = 0.3 (its lower face at y = 0.3 - 0.00635).
std::string pushScene() {
  static std::string path = [] {
    std::string p = scratch() + "/push-scene.json";
    std::ofstream(p) << R"({"format": "lcnp-scene/1", "name": "push-cli", "workspace": [0, 0, 0.4572, 0.4572],
      "obstacles": [{"id": "wall-top", "wall": {"from": [0.05, 0.3], "to": [0.4, 0.3], "thickness": 0.0127}}],
      "objects": [{"id": "sq", "polygon": {"outer": [[-0.0254, -0.0254], [0.0254, -0.0254], [0.0254, 0.0254], [-0.0254, 0.0254]], "holes": []}}],
      "tasks": [{"id": "t", "object": "sq", "start": {"x": 0.2, "y": 0.2, "theta_deg": 0}, "goal": {"x": 0.3, "y": 0.1, "theta_deg": 0}}]})";
    return p;
  }();
  return path;
}

json pushJson(const std::string& extra) {
  Result r = runLcnp("push " + quote(pushScene()) + " --object sq " + extra + " --json");
  EXPECT_EQ(r.code, 0) << r.err;
  return r.code == 0 ? json::parse(r.out) : json::object();
}

} // namespace

TEST(CliPush, CentredPushAlongTheNormalTranslatesTheSquare) {
  // The pusher starts 2.46 cm below the square's lower edge and moves 3 cm up: 0.54 cm of contact travel.
  json j = pushJson("--action 0.2 0.15 0 0.03");
  ASSERT_FALSE(j.empty());
  EXPECT_TRUE(j["contact"].get<bool>());
  EXPECT_FALSE(j["slipped_off"].get<bool>());
  EXPECT_EQ(j["mode"], "stick");
  EXPECT_NEAR(j["pose_after"][0].get<double>(), 0.2, 1e-6);
  EXPECT_NEAR(j["pose_after"][1].get<double>(), 0.2 + 0.03 - (0.2 - 0.0254 - 0.15), 1e-5);
  EXPECT_NEAR(j["pose_after"][2].get<double>(), 0.0, 1e-4);
  EXPECT_NEAR(j["pusher_travel"].get<double>(), 0.03 - (0.2 - 0.0254 - 0.15), 1e-5);
  EXPECT_TRUE(j["collisions"].empty());
}

TEST(CliPush, AMissedPushMovesNothing) {
  json j = pushJson("--action 0.05 0.05 0.02 0");
  ASSERT_FALSE(j.empty());
  EXPECT_FALSE(j["contact"].get<bool>());
  EXPECT_EQ(j["pose_after"], j["pose_before"]);
  EXPECT_EQ(j["mode"], "none");
}

TEST(CliPush, TheWallStopsTheSquareAndIsReported) {
  for (const char* response : {"sequential", "penalty"}) {
    // Push 15 cm up: the square's top edge would pass y = 0.3 without the wall.
    json j = pushJson(std::string("--action 0.2 0.17 0 0.15 --response ") + response);
    ASSERT_FALSE(j.empty());
    const double top = j["pose_after"][1].get<double>() + 0.0254;
    EXPECT_LE(top, 0.3 - 0.00635 + 1e-6) << response;  // never inside the wall
    EXPECT_GE(top, 0.3 - 0.00635 - 2e-3) << response;  // and it got there
    ASSERT_FALSE(j["collisions"].empty()) << response;
    EXPECT_EQ(j["collisions"][0]["obstacle"], "wall-top") << response;
  }
}

TEST(CliPush, BadInputExitsTwo) {
  EXPECT_EQ(runLcnp("push " + quote(pushScene()) + " --object sq --action 0.2 0.15 0").code, 2);
  EXPECT_EQ(runLcnp("push " + quote(pushScene()) + " --object ghost --action 0.2 0.15 0 0.03").code, 2);
  EXPECT_EQ(runLcnp("push " + quote(pushScene()) + " --object sq --action 0.2 0.15 0 0.03 --response bounce").code, 2);
  std::string bad = scratch() + "/bad-support.json";
  std::ofstream(bad) << R"({"points": [[0, 0]], "weights": [1, 2]})";
  Result r = runLcnp("push " + quote(pushScene()) + " --object sq --action 0.2 0.15 0 0.03 --support " + quote(bad));
  EXPECT_EQ(r.code, 2);
  EXPECT_FALSE(r.err.empty());
}

TEST(CliReplayPush, OneRecordedPushPrintsItsComparison) {
  const std::string dir = std::string(LCNP_SHARED_DIR) + "/data/mit-push/train";
  if (!std::filesystem::is_directory(dir)) GTEST_SKIP() << "no recorded pushes at " << dir;
  std::string file;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".json") { file = e.path().string(); break; }
  ASSERT_FALSE(file.empty());
  Result r = runLcnp("replay-push " + quote(file) + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  json j = json::parse(r.out);
  for (const char* k : {"predicted_final_pose", "measured_final_pose", "final_position_error_mm",
                        "final_angle_error_deg", "push_distance_mm", "mean_position_error_mm"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["predicted_final_pose"].size(), 3u);
  // The reported error is the distance between the two printed poses.
  double dx = j["predicted_final_pose"][0].get<double>() - j["measured_final_pose"][0].get<double>();
  double dy = j["predicted_final_pose"][1].get<double>() - j["measured_final_pose"][1].get<double>();
  EXPECT_NEAR(std::hypot(dx, dy) * 1000.0, j["final_position_error_mm"].get<double>(), 1e-6);
  EXPECT_GT(j["push_distance_mm"].get<double>(), 10.0);
}

TEST(CliReplayPush, BadFilesExitTwo) {
  EXPECT_EQ(runLcnp("replay-push /no/such/push.json").code, 2);
  std::string bad = scratch() + "/bad-push.json";
  std::ofstream(bad) << R"({"not": "a push"})";
  Result r = runLcnp("replay-push " + quote(bad) + " --json");
  EXPECT_EQ(r.code, 2);
  EXPECT_FALSE(r.err.empty());
}
