// lcnp-studio's tools and panels under Xvfb: the polygon tool, run log save/load and replay with the
// scrubber, the metrics plots, the parameters panel, the backend switch, the camera and arm panels,
// the keyboard shortcuts and dropped files with the unsaved guard. Each test drives the real program
// with a --script and checks the screenshots and their geometry sidecars.
#include "core/scene/scene_io.h"
#include "tests/ui/ui_util.h"

#include <gtest/gtest.h>

#include <sstream>

using namespace uitest;

namespace {

// where the table view puts things at 1280×800 in the table layout
ViewMap tableMap(const std::string& name) {
  fs::path probe = outDir() / (name + "-probe.png");
  RunResult r = run(kScene + " --frames 2 --screenshot " + probe.string() + " --script " +
                    writeScript(name + "-probe.json", nlohmann::json::array({{{"action", "select_view"}, {"view", "table"}}})));
  EXPECT_EQ(r.code, 0) << r.out;
  return ViewMap(loadJson(probe.string() + ".json")["table"]);
}

void click(nlohmann::json& script, double x, double y) {
  script.push_back({{"action", "mouse"}, {"x", x}, {"y", y}, {"down", false}});
  script.push_back({{"action", "mouse"}, {"down", true}});
  script.push_back({{"action", "mouse"}, {"down", false}});
}

int countColour(const Image& im, int x0, int y0, int x1, int y1, std::array<int, 3> c, int tol) {
  int n = 0;
  for (int y = std::max(0, y0); y < std::min(im.h, y1); ++y)
    for (int x = std::max(0, x0); x < std::min(im.w, x1); ++x) {
      auto p = im.at(x, y);
      n += std::abs(p[0] - c[0]) <= tol && std::abs(p[1] - c[1]) <= tol && std::abs(p[2] - c[2]) <= tol;
    }
  return n;
}

std::vector<nlohmann::json> readJsonLines(const std::string& file) {
  std::ifstream in(file);
  std::vector<nlohmann::json> out;
  std::string line;
  while (std::getline(in, line))
    if (!line.empty()) out.push_back(nlohmann::json::parse(line));
  return out;
}

Pose2 poseOf(const nlohmann::json& j) { return {j["x"].get<double>(), j["y"].get<double>(), degToRad(j["theta_deg"].get<double>())}; }

} // namespace

TEST(StudioPolygon, DrawnVerticesBecomeAnUndoableObstacleAndBadOutlinesAreRefused) {
  if (!haveXvfb()) GTEST_SKIP() << "xvfb-run is not installed";
  ViewMap m = tableMap("polygon");
  fs::path d = outDir();
  // a square in free table, clicked clockwise (the studio turns it counter-clockwise)
  const std::vector<Vec2> square = {{0.36, 0.25}, {0.36, 0.31}, {0.42, 0.31}, {0.42, 0.25}};
  nlohmann::json script = nlohmann::json::array({{{"action", "select_view"}, {"view", "table"}},
                                                 {{"action", "key"}, {"key", "p"}}});  // P: the polygon tool
  for (Vec2 v : square) click(script, m.px(v.x), m.py(v.y));
  click(script, m.px(square[0].x), m.py(square[0].y));  // on the first vertex: closes it
  script.push_back({{"action", "mouse"}, {"x", 1250}, {"y", 700}});
  script.push_back({{"action", "screenshot"}, {"file", (d / "polygon.png").string()}});
  script.push_back({{"action", "save"}, {"file", (d / "polygon-scene.json").string()}});
  // a crossed outline: the closing edge crosses the second edge, Enter is refused
  const std::vector<Vec2> bow = {{0.36, 0.05}, {0.42, 0.05}, {0.36, 0.12}, {0.42, 0.12}};
  for (Vec2 v : bow) click(script, m.px(v.x), m.py(v.y));
  script.push_back({{"action", "key"}, {"key", "enter"}});
  script.push_back({{"action", "screenshot"}, {"file", (d / "polygon-refused.png").string()}});
  script.push_back({{"action", "key"}, {"key", "escape"}});  // cancels the draft
  script.push_back({{"action", "screenshot"}, {"file", (d / "polygon-cancelled.png").string()}});
  script.push_back({{"action", "key"}, {"key", "z"}, {"ctrl", true}});  // Ctrl+Z: the polygon goes
  script.push_back({{"action", "save"}, {"file", (d / "polygon-undone.json").string()}});
  RunResult r = run(kScene + " --frames 1 --script " + writeScript("polygon.json", script));
  ASSERT_EQ(r.code, 0) << r.out;

  Scene before = loadScene(kScene);
  Scene after = loadScene((d / "polygon-scene.json").string());
  ASSERT_EQ(after.obstacles.size(), before.obstacles.size() + 1);
  const Obstacle& p = after.obstacles.back();
  EXPECT_EQ(p.id, "polygon-1");
  ASSERT_EQ(p.polygon.outer.size(), 4u);
  EXPECT_GT(signedArea(p.polygon.outer), 0) << "outline not turned counter-clockwise";
  for (Vec2 v : square) {
    double best = 1e9;
    for (Vec2 q : p.polygon.outer) best = std::min(best, norm(q - v));
    EXPECT_LT(best * m.scale, 1.5) << "vertex " << v.x << ", " << v.y;
  }
  // the new obstacle's colour (selected) fills where the vertices were
  Image im = loadPng((d / "polygon.png").string());
  Polygon drawn{{square[0], square[3], square[2], square[1]}, {}};
  EXPECT_GT(interiorMatch(im, m, drawn, roleColour(Role::SelectedObject), 6, nullptr), 0.75);
  // refused: the message, the draft kept; then Esc drops it, nothing added
  nlohmann::json g = loadJson((d / "polygon-refused.png.json").string());
  EXPECT_NE(g["status_text"].get<std::string>().find("refused"), std::string::npos) << g["status_text"];
  EXPECT_NE(g["status_text"].get<std::string>().find("intersects itself"), std::string::npos) << g["status_text"];
  EXPECT_EQ(g["polygon_draft"].size(), 4u);
  EXPECT_EQ(g["scene"]["obstacles"].get<size_t>(), before.obstacles.size() + 1);
  g = loadJson((d / "polygon-cancelled.png.json").string());
  EXPECT_EQ(g["polygon_draft"].size(), 0u);
  EXPECT_EQ(g["scene"]["obstacles"].get<size_t>(), before.obstacles.size() + 1);
  Scene undone = loadScene((d / "polygon-undone.json").string());
  EXPECT_EQ(undone.obstacles.size(), before.obstacles.size());
}

TEST(StudioReplay, SavedRunLogReplaysAndTheScrubberMovesThePose) {
  if (!haveXvfb()) GTEST_SKIP() << "xvfb-run is not installed";
  fs::path d = outDir();
  fs::path log = d / "replay-run.jsonl", bad = d / "replay-bad.jsonl";
  fs::remove(log);
  std::ofstream(bad) << "{\"cycle\": 0, \"t\": \n not json at all\n";
  nlohmann::json script = nlohmann::json::array({
      {{"action", "wait_cspace"}},
      {{"action", "plan"}},
      {{"action", "step"}, {"n", 12}},
      {{"action", "save_run_log"}, {"file", log.string()}},
      {{"action", "reset"}},
      {{"action", "select_view"}, {"view", "table"}},
      {{"action", "panel"}, {"tab", "run"}},
      {{"action", "drop"}, {"files", {log.string()}}},  // a dropped .jsonl replays
      {{"action", "scrub"}, {"record", 0}},
      {{"action", "screenshot"}, {"file", (d / "replay-first.png").string()}},
      {{"action", "scrub"}, {"record", 100}},  // clamped to the last
      {{"action", "screenshot"}, {"file", (d / "replay-last.png").string()}},
      {{"action", "key"}, {"key", "left"}},
      {{"action", "screenshot"}, {"file", (d / "replay-back.png").string()}},
      {{"action", "drop"}, {"files", {bad.string()}}},  // a bad log: a message, the replay stays
      {{"action", "screenshot"}, {"file", (d / "replay-bad.png").string()}},
      {{"action", "key"}, {"key", "escape"}},  // back to live
      {{"action", "screenshot"}, {"file", (d / "replay-live.png").string()}},
  });
  RunResult r = run(kScene + " --frames 1 --script " + writeScript("replay.json", script));
  ASSERT_EQ(r.code, 0) << r.out;
  std::vector<nlohmann::json> recs = readJsonLines(log.string());
  ASSERT_GE(recs.size(), 12u);
  int pushes = 0;
  for (const auto& rec : recs) pushes += !rec["push"].is_null();
  EXPECT_EQ(pushes, 12);

  Scene s = loadScene(kScene);
  const Polygon& peg = s.findObject("peg")->polygon;
  nlohmann::json g0 = loadJson((d / "replay-first.png.json").string());
  nlohmann::json g1 = loadJson((d / "replay-last.png.json").string());
  ASSERT_TRUE(g0["replay"]["active"].get<bool>());
  EXPECT_EQ(g0["replay"]["records"].get<size_t>(), recs.size());
  EXPECT_EQ(g0["replay"]["shown"]["record"], 0);
  EXPECT_EQ(g1["replay"]["shown"]["record"].get<size_t>(), recs.size() - 1);
  const Pose2 p0 = poseOf(recs.front()["true"]), p1 = poseOf(recs.back()["true"]);
  EXPECT_NEAR(g0["replay"]["shown"]["true"][0].get<double>(), p0.x, 1e-9);
  EXPECT_NEAR(g1["replay"]["shown"]["true"][0].get<double>(), p1.x, 1e-9);
  // the object is drawn at the scrubbed record's pose: where it is at the last record and was not at
  // the first, the object colour shows only in the second picture
  ViewMap m(g0["table"]);
  Image a = loadPng((d / "replay-first.png").string()), b = loadPng((d / "replay-last.png").string());
  const Polygon at0 = transformed(peg, p0), at1 = transformed(peg, p1);
  int only1 = 0, in_a = 0, in_b = 0;
  Box2 bb = bounds(at1);
  for (double x = bb.xmin; x <= bb.xmax; x += 2.0 / m.scale)
    for (double y = bb.ymin; y <= bb.ymax; y += 2.0 / m.scale) {
      if (!pointInPolygon(at1, {x, y}) || boundaryDistance(at1, {x, y}) < 4 / m.scale) continue;
      if (pointInPolygon(at0, {x, y}) || boundaryDistance(at0, {x, y}) < 4 / m.scale) continue;
      ++only1;
      in_a += near(a.at(m.px(x), m.py(y)), roleColour(Role::Object), 30);
      in_b += near(b.at(m.px(x), m.py(y)), roleColour(Role::Object), 30);
    }
  ASSERT_GT(only1, 20) << "the run did not move the peg far enough to tell the records apart";
  EXPECT_GT(double(in_b) / only1, 0.6);
  EXPECT_LT(double(in_a) / only1, 0.1);
  // step back with ←
  nlohmann::json gb = loadJson((d / "replay-back.png.json").string());
  EXPECT_EQ(gb["replay"]["shown"]["record"].get<size_t>(), recs.size() - 2);
  // a clear REPLAY mark: the orange status-bar button while replaying, none when live
  const std::array<int, 3> orange{217, 115, 13};
  EXPECT_GT(countColour(b, 0, b.h - 30, b.w, b.h, orange, 12), 200);
  Image live = loadPng((d / "replay-live.png").string());
  EXPECT_LT(countColour(live, 0, live.h - 30, live.w, live.h, orange, 12), 20);
  nlohmann::json gl = loadJson((d / "replay-live.png.json").string());
  EXPECT_FALSE(gl["replay"]["active"].get<bool>());
  // the bad log: a message, no crash, the replay it had is kept
  nlohmann::json gbad = loadJson((d / "replay-bad.png.json").string());
  EXPECT_NE(gbad["status_text"].get<std::string>().find("run log not opened"), std::string::npos) << gbad["status_text"];
  EXPECT_NE(gbad["status_text"].get<std::string>().find("replay-bad.jsonl"), std::string::npos) << gbad["status_text"];
  EXPECT_TRUE(gbad["replay"]["active"].get<bool>());
  EXPECT_EQ(gbad["replay"]["records"].get<size_t>(), recs.size());
  // the metrics plots of the replayed log: series as long as the log, the plot lines drawn
  const auto& mt = gb["metrics"];
  ASSERT_TRUE(mt.is_object()) << gb.dump();
  EXPECT_EQ(mt["records"].get<size_t>(), recs.size());
  EXPECT_EQ(mt["pushes_total"].get<int>(), 12);
  ASSERT_EQ(mt["plots"].size(), 2u);  // millimetres (to the goal, off the path) and pushes
  Image bk = loadPng((d / "replay-back.png").string());
  for (const auto& plot : mt["plots"]) {
    const auto& rect = plot["rect"];
    const auto& area = plot["area"];
    int x0 = rect[0], y0 = rect[1], x1 = rect[2], y1 = rect[3];
    int ax0 = area[0], ay0 = area[1], ax1 = area[2], ay1 = area[3];
    EXPECT_GT(x1 - x0, 100);
    EXPECT_LE(y1, bk.h) << "the plot is on screen at 1280×800";
    // the y tick labels left of the area, the x tick labels under it, the legend line above it,
    // and a curve inside (pixel checks on those regions)
    EXPECT_GT(countColour(bk, x0, ay0 - 8, ax0 - 4, ay1 + 8, {200, 200, 200}, 40), 15) << "y tick labels of " << plot.dump();
    EXPECT_GT(countColour(bk, ax0, ay1 + 2, ax1, y1, {200, 200, 200}, 40), 15) << "x tick labels of " << plot.dump();
    EXPECT_GT(countColour(bk, x0, y0, x1, ay0, {230, 230, 230}, 30), 20) << "legend text of " << plot.dump();
    EXPECT_GE(plot["yticks"].size(), 2u);
    EXPECT_TRUE(plot["legend_fits"].get<bool>()) << plot["legend"];
  }
  const auto& mm = mt["plots"][0];
  EXPECT_GT(countColour(bk, int(mm["area"][0]), int(mm["area"][1]), int(mm["area"][2]), int(mm["area"][3]), {110, 190, 255}, 20), 30)
      << "the distance-to-goal curve";
  EXPECT_GT(countColour(bk, int(mm["rect"][0]), int(mm["rect"][1]), int(mm["rect"][2]), int(mm["area"][1]), {110, 190, 255}, 20), 10)
      << "its legend swatch";
  EXPECT_NE(mm["legend"][0].get<std::string>().find("(mm)"), std::string::npos) << "the unit in the legend";
}

TEST(StudioParams, PanelValuesReachTheSessionAndBadOnesShowTheMessage) {
  if (!haveXvfb()) GTEST_SKIP() << "xvfb-run is not installed";
  fs::path d = outDir();
  nlohmann::json script = nlohmann::json::array({
      {{"action", "wait_cspace"}},
      {{"action", "panel"}, {"tab", "params"}},
      {{"action", "param"}, {"name", "k"}, {"value", 7}},
      {{"action", "param"}, {"name", "push_length"}, {"value", 0.03}},
      {{"action", "param"}, {"name", "sensing_noise"}, {"value", false}},
      {{"action", "param"}, {"name", "metric"}, {"value", "split"}},
      {{"action", "param"}, {"name", "l"}, {"value", 99}, {"expect_error", true}},
      {{"action", "param"}, {"name", "metric"}, {"value", "manhattan"}, {"expect_error", true}},
      {{"action", "wait_idle"}},
      {{"action", "screenshot"}, {"file", (d / "params.png").string()}},
  });
  RunResult r = run(kScene + " --frames 1 --script " + writeScript("params.json", script));
  ASSERT_EQ(r.code, 0) << r.out;
  nlohmann::json g = loadJson((d / "params.png.json").string());
  EXPECT_EQ(g["panel_tab"], "params");
  const auto& p = g["params"];  // the Session's snapshot
  EXPECT_EQ(p["k"], 7);
  EXPECT_DOUBLE_EQ(p["push_length"].get<double>(), 0.03);
  EXPECT_EQ(p["sensing_noise"], false);
  EXPECT_EQ(p["metric"], "split");
  EXPECT_EQ(p["l"], 5) << "a refused value must not reach the Session";
  ASSERT_TRUE(g["param_errors"].contains("l"));
  EXPECT_NE(g["param_errors"]["l"].get<std::string>().find("/l"), std::string::npos) << g["param_errors"];
  ASSERT_TRUE(g["param_errors"].contains("metric"));
  // the messages are shown in the panel, in the error colour
  Image im = loadPng((d / "params.png").string());
  EXPECT_GT(countColour(im, 0, 40, 310, im.h - 30, {255, 102, 77}, 20), 30);
  // an accepted value is not refused afterwards in the same run (a run uses it): a second script
  // checks that a bad script value fails the script when it was expected to pass
  RunResult bad = run(kScene + " --frames 1 --script " +
                      writeScript("params-bad.json", nlohmann::json::array({{{"action", "param"}, {"name", "k"}, {"value", 0}}})));
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_NE(bad.out.find("param"), std::string::npos) << bad.out;
}

TEST(StudioParams, TheProfileComboAppliesAProfileAndNamesTheChangesOnTop) {
  if (!haveXvfb()) GTEST_SKIP() << "xvfb-run is not installed";
  fs::path d = outDir();
  nlohmann::json script = nlohmann::json::array({
      {{"action", "wait_cspace"}},
      {{"action", "panel"}, {"tab", "params"}},
      {{"action", "profile"}, {"name", "thesis"}},
      {{"action", "param"}, {"name", "k"}, {"value", 6}},
      {{"action", "wait_idle"}},
      {{"action", "screenshot"}, {"file", (d / "profile.png").string()}},
  });
  RunResult r = run(kScene + " --frames 1 --script " + writeScript("profile.json", script));
  ASSERT_EQ(r.code, 0) << r.out;
  nlohmann::json g = loadJson((d / "profile.png.json").string());
  EXPECT_EQ(g["profile"], "thesis");
  EXPECT_EQ(g["params"]["push_levels"], 1);
  EXPECT_EQ(g["profile_changes"], nlohmann::json({{"k", 6}}));
  RunResult bad = run(kScene + " --frames 1 --script " +
                      writeScript("profile-bad.json", nlohmann::json::array({{{"action", "profile"}, {"name", "nope"}}})));
  EXPECT_EQ(bad.code, 2) << bad.out;
}

TEST(StudioBackend, SwitchIsShownAndItsErrorsReported) {
  if (!haveXvfb()) GTEST_SKIP() << "xvfb-run is not installed";
  fs::path d = outDir();
  nlohmann::json script = nlohmann::json::array({
      {{"action", "wait_cspace"}},
      {{"action", "plan"}},
      {{"action", "panel"}, {"tab", "backend"}},
      {{"action", "screenshot"}, {"file", (d / "backend-sim.png").string()}},
      {{"action", "backend"}, {"name", "rig"}, {"address", "no-port-here"}},
      {{"action", "screenshot"}, {"file", (d / "backend-bad-address.png").string()}},
      // nothing listens on port 9 (discard): a rig there cannot be reached
      {{"action", "backend"}, {"name", "rig"}, {"address", "127.0.0.1:9"}},
      {{"action", "key"}, {"key", "o"}},  // a step: posted, its failure lands in the snapshot
      {{"action", "wait_idle"}},
      {{"action", "screenshot"}, {"file", (d / "backend-rig.png").string()}},
      {{"action", "backend"}, {"name", "sim"}},
      {{"action", "reset"}},
      {{"action", "step"}},
      {{"action", "screenshot"}, {"file", (d / "backend-sim-again.png").string()}},
  });
  RunResult r = run(kScene + " --frames 1 --script " + writeScript("backend.json", script));
  ASSERT_EQ(r.code, 0) << r.out;
  const std::array<int, 3> sim_blue{153, 204, 255}, rig_orange{255, 178, 51};
  auto statusBar = [](const Image& im, std::array<int, 3> c) { return countColour(im, 0, im.h - 28, 260, im.h, c, 30); };
  nlohmann::json g = loadJson((d / "backend-sim.png.json").string());
  EXPECT_EQ(g["backend"]["active"], "sim");
  Image im = loadPng((d / "backend-sim.png").string());
  EXPECT_GT(statusBar(im, sim_blue), 20) << "the active backend is shown in the status bar";
  EXPECT_LT(statusBar(im, rig_orange), 5);

  g = loadJson((d / "backend-bad-address.png.json").string());
  EXPECT_EQ(g["backend"]["choice"], "rig");
  EXPECT_FALSE(g["backend"]["error"].get<std::string>().empty());
  EXPECT_EQ(g["backend"]["active"], "sim");

  g = loadJson((d / "backend-rig.png.json").string());
  im = loadPng((d / "backend-rig.png").string());
  if (g["backend"]["active"] == "rig") {
    // the rig is built in: the run fails with the world fault, the status bar says Rig
    EXPECT_NE(g["backend"]["message"].get<std::string>().find("world fault"), std::string::npos) << g["backend"].dump();
    EXPECT_GT(statusBar(im, rig_orange), 20);
  } else {
    // no rig backend in this build: the switch says so and the Sim stays
    EXPECT_NE(g["backend"]["error"].get<std::string>().find("rig"), std::string::npos) << g["backend"].dump();
    EXPECT_GT(statusBar(im, sim_blue), 20);
  }
  g = loadJson((d / "backend-sim-again.png.json").string());
  EXPECT_EQ(g["backend"]["active"], "sim");
  ASSERT_TRUE(g.contains("run"));
  EXPECT_EQ(g["run"]["pushes"], 1);
}

TEST(StudioHardware, CameraPanelShowsTheFrameDetectionsAndArmPanelTheArmAndEStop) {
  if (!haveXvfb()) GTEST_SKIP() << "xvfb-run is not installed";
  fs::path d = outDir();
  // a recorded rig status (docs/rig-protocol.md): the Puma's 7 frame points, the push's waypoints
  const nlohmann::json status = {
      {"kind", "rig"}, {"address", "10.0.0.5:7650"}, {"link", "up"}, {"heartbeat_age_ms", 35}, {"estop", false},
      {"faults", nlohmann::json::array()}, {"last_error", ""}, {"pushes", 7},
      {"arm", {{"joints", {0.1, -0.5, 0.3, 0, 0.4, 0}},
               {"frames", {{0, 0, 0}, {0, 0, 0.66}, {0.2, 0.1, 0.8}, {0.4, 0.15, 0.7}, {0.5, 0.2, 0.45}, {0.55, 0.2, 0.3}, {0.58, 0.22, 0.2}}},
               {"tool", {0.58, 0.22, 0.12}},
               {"waypoints", {{0.5, 0.2, 0.2}, {0.55, 0.25, 0.12}, {0.6, 0.3, 0.12}, {0.62, 0.32, 0.2}}},
               {"trajectory_progress", 0.4}, {"queue", 2}, {"moving", true}}},
      {"camera", {{"frames", 120}, {"last_stamp_s", 12.5}, {"age_ms", 40}, {"stale", false}}}};
  nlohmann::json script = nlohmann::json::array({
      {{"action", "wait_cspace"}},
      {{"action", "select_view"}, {"view", "hardware"}},
      {{"action", "wait_camera"}},
      {{"action", "frames"}, {"n", 2}},
      {{"action", "screenshot"}, {"file", (d / "hardware-sim.png").string()}},
      {{"action", "arm_status"}, {"status", status}},
      {{"action", "screenshot"}, {"file", (d / "hardware-rig.png").string()}},
      // the Sim with a push chosen: the arm panel previews it on the Puma
      {{"action", "arm_status"}},
      {{"action", "plan"}},
      {{"action", "step"}},
      {{"action", "screenshot"}, {"file", (d / "hardware-preview.png").string()}},
  });
  RunResult r = run(kScene + " --frames 1 --script " + writeScript("hardware.json", script));
  ASSERT_EQ(r.code, 0) << r.out;
  nlohmann::json g = loadJson((d / "hardware-sim.png.json").string());
  Image im = loadPng((d / "hardware-sim.png").string());
  const auto& cam = g["camera"];
  ASSERT_TRUE(cam["visible"].get<bool>());
  ASSERT_TRUE(cam.contains("view")) << cam.dump();
  const double ox = cam["image_origin"][0], oy = cam["image_origin"][1], sc = cam["image_scale"];
  const auto& dets = cam["view"]["detections"];
  ASSERT_GE(dets.size(), 1u);
  const std::array<int, 3> green{40, 230, 90}, magenta{255, 60, 220};
  for (const auto& det : dets) {
    const bool amb = det["ambiguous"];
    const auto& ol = det["outline_px"];
    ASSERT_GE(ol.size(), 3u);
    // the outline colour along the outline's edges (midpoints, ±1 px)
    int on = 0;
    for (size_t i = 0; i < ol.size(); ++i) {
      const auto& a = ol[i];
      const auto& b = ol[(i + 1) % ol.size()];
      const double mx = ox + sc * 0.5 * (a[0].get<double>() + b[0].get<double>());
      const double my = oy + sc * 0.5 * (a[1].get<double>() + b[1].get<double>());
      on += countColour(im, int(mx) - 1, int(my) - 1, int(mx) + 2, int(my) + 2, amb ? magenta : green, 40) > 0;
    }
    EXPECT_GE(on, int(ol.size()) - 1) << det["model"];
    // inside the outline, the object's dark pixels of the camera frame
    Polygon poly;
    for (const auto& p : ol) poly.outer.push_back({ox + sc * p[0].get<double>(), oy + sc * p[1].get<double>()});
    if (signedArea(poly.outer) < 0) std::reverse(poly.outer.begin(), poly.outer.end());
    Box2 b = bounds(poly);
    int n = 0, dark = 0;
    for (double y = b.ymin; y <= b.ymax; y += 2)
      for (double x = b.xmin; x <= b.xmax; x += 2) {
        if (!pointInPolygon(poly, {x, y}) || boundaryDistance(poly, {x, y}) < 4) continue;
        auto p = im.at(x, y);
        if (std::abs(p[0] - p[1]) > 8 || std::abs(p[1] - p[2]) > 8) continue;  // the label and marks drawn on top
        ++n;
        dark += p[0] < 110;
      }
    ASSERT_GT(n, 10);
    EXPECT_GT(double(dark) / n, 0.8) << det["model"];
  }
  // the calibration points are marked
  const std::array<int, 3> yellow{255, 220, 40};
  const auto& pts = cam["view"]["calibration"]["points"];
  ASSERT_GE(pts.size(), 1u);
  for (const auto& p : pts) {
    const double x = ox + sc * p["image"][0].get<double>(), y = oy + sc * p["image"][1].get<double>();
    EXPECT_GT(countColour(im, int(x) - 6, int(y) - 6, int(x) + 7, int(y) + 7, yellow, 40), 4);
  }
  // the arm panel under the Sim: the E-STOP, no arm drawn
  const auto& arm = g["arm"];
  ASSERT_TRUE(arm["visible"].get<bool>());
  const double ex0 = arm["estop"][0], ey0 = arm["estop"][1], ex1 = arm["estop"][2], ey1 = arm["estop"][3];
  EXPECT_GT(ex1 - ex0, 100);
  EXPECT_GT(ey1 - ey0, 30);
  const std::array<int, 3> red{204, 13, 13}, link{255, 150, 40};
  EXPECT_GT(countColour(im, int(ex0), int(ey0), int(ex1), int(ey1), red, 12), int(0.7 * (ex1 - ex0) * (ey1 - ey0)));
  const int arm_x0 = int(ex0), arm_x1 = int(ex1);
  EXPECT_LT(countColour(im, arm_x0, int(ey1), arm_x1, im.h - 30, link, 20), 10);
  // with the rig status: the links of the arm in their colour, the waypoints
  Image rig = loadPng((d / "hardware-rig.png").string());
  nlohmann::json gr = loadJson((d / "hardware-rig.png.json").string());
  const double ay0 = gr["arm"]["origin"][1];
  EXPECT_GT(countColour(rig, arm_x0, int(ay0), arm_x1, rig.h - 30, link, 20), 300);
  EXPECT_GT(countColour(rig, arm_x0, int(ay0), arm_x1, rig.h - 30, {60, 200, 255}, 20), 20);
  EXPECT_GT(countColour(rig, int(ex0), int(ey0), int(ex1), int(ey1), red, 12), int(0.7 * (ex1 - ex0) * (ey1 - ey0)));

  // the Sim's preview of the chosen push: the arm planned and drawn
  nlohmann::json gp = loadJson((d / "hardware-preview.png.json").string());
  const auto& pv = gp["arm"]["preview"];
  ASSERT_TRUE(pv.is_object() && pv.contains("ok")) << gp["arm"].dump();
  if (pv["ok"].get<bool>()) {
    EXPECT_EQ(pv["arm"]["frames"].size(), 7u);
    Image prev = loadPng((d / "hardware-preview.png").string());
    EXPECT_GT(countColour(prev, arm_x0, int(gp["arm"]["origin"][1].get<double>()), arm_x1, prev.h - 30, link, 20), 300);
  } else {
    EXPECT_FALSE(pv["reason"].get<std::string>().empty());
  }

  // a second run clicks the E-STOP and a detection's reference point with the mouse
  const auto& det = dets[0];
  const double cx = ox + sc * det["x_px"].get<double>(), cy = oy + sc * det["y_px"].get<double>();
  nlohmann::json clicks = nlohmann::json::array({{{"action", "wait_cspace"}},
                                                 {{"action", "select_view"}, {"view", "hardware"}},
                                                 {{"action", "wait_camera"}},
                                                 {{"action", "frames"}, {"n", 2}}});
  click(clicks, 0.5 * (ex0 + ex1), 0.5 * (ey0 + ey1));
  click(clicks, cx, cy);
  clicks.push_back({{"action", "screenshot"}, {"file", (d / "hardware-clicks.png").string()}});
  // a malformed status (wrong types everywhere) is drawn as far as it goes, never a crash
  clicks.push_back({{"action", "arm_status"},
                    {"status", {{"kind", 3}, {"link", 5}, {"faults", "x"}, {"arm", {{"frames", {{1, 2}, "a", {0, 0, 1}}}, {"joints", "no"},
                                                                                   {"trajectory_progress", "half"}, {"waypoints", 7}}},
                                {"camera", {{"frames", "many"}}}}}});
  clicks.push_back({{"action", "frames"}, {"n", 3}});
  clicks.push_back({{"action", "arm_status"}, {"status", {{"arm", {1, 2, 3}}, {"link", "up"}}}});
  clicks.push_back({{"action", "frames"}, {"n", 3}});
  r = run(kScene + " --frames 1 --script " + writeScript("hardware-clicks.json", clicks));
  ASSERT_EQ(r.code, 0) << r.out;
  nlohmann::json gc = loadJson((d / "hardware-clicks.png.json").string());
  EXPECT_EQ(gc["arm"]["estops"], 1);
  ASSERT_TRUE(gc["camera"].contains("click_table")) << gc["camera"].dump();
  // the table point under the detection's reference point is where the recognizer put the object
  ASSERT_TRUE(det.contains("x_m"));
  EXPECT_NEAR(gc["camera"]["click_table"][0].get<double>(), det["x_m"].get<double>(), 0.003);
  EXPECT_NEAR(gc["camera"]["click_table"][1].get<double>(), det["y_m"].get<double>(), 0.003);
}

TEST(StudioShortcuts, SpaceORAndCtrlZThroughTheKeyboard) {
  if (!haveXvfb()) GTEST_SKIP() << "xvfb-run is not installed";
  fs::path d = outDir();
  nlohmann::json script = nlohmann::json::array({
      {{"action", "wait_cspace"}},
      {{"action", "plan"}},
      {{"action", "key"}, {"key", "o"}},  // O: one step
      {{"action", "wait_idle"}},
      {{"action", "screenshot"}, {"file", (d / "keys-o.png").string()}},
      {{"action", "speed"}, {"steps_per_s", 0}},  // Space runs the Session's own run at full speed
      {{"action", "key"}, {"key", "space"}},
      {{"action", "frames"}, {"n", 20}},
      {{"action", "key"}, {"key", "space"}},  // and pauses it
      {{"action", "wait_idle"}},
      {{"action", "screenshot"}, {"file", (d / "keys-space.png").string()}},
      {{"action", "key"}, {"key", "r"}},  // R: reset
      {{"action", "wait_idle"}},
      {{"action", "screenshot"}, {"file", (d / "keys-r.png").string()}},
      {{"action", "place"}, {"shape", "square-2"}, {"x", 0.38}, {"y", 0.28}},
      {{"action", "screenshot"}, {"file", (d / "keys-placed.png").string()}},
      {{"action", "key"}, {"key", "z"}, {"ctrl", true}},
      {{"action", "screenshot"}, {"file", (d / "keys-undo.png").string()}},
      {{"action", "key"}, {"key", "y"}, {"ctrl", true}},
      {{"action", "screenshot"}, {"file", (d / "keys-redo.png").string()}},
  });
  RunResult r = run(kScene + " --frames 1 --script " + writeScript("keys.json", script));
  ASSERT_EQ(r.code, 0) << r.out;
  nlohmann::json g = loadJson((d / "keys-o.png.json").string());
  ASSERT_TRUE(g.contains("run")) << "O did not step";
  EXPECT_EQ(g["run"]["pushes"], 1);
  g = loadJson((d / "keys-space.png.json").string());
  ASSERT_TRUE(g.contains("run"));
  EXPECT_GT(g["run"]["pushes"].get<int>(), 1) << "Space did not run";
  EXPECT_NE(g["run"]["status"], "running");
  g = loadJson((d / "keys-r.png.json").string());
  EXPECT_FALSE(g.contains("run")) << "R did not reset";
  const size_t n = loadScene(kScene).obstacles.size();
  EXPECT_EQ(loadJson((d / "keys-placed.png.json").string())["scene"]["obstacles"].get<size_t>(), n + 1);
  EXPECT_EQ(loadJson((d / "keys-undo.png.json").string())["scene"]["obstacles"].get<size_t>(), n);
  EXPECT_EQ(loadJson((d / "keys-redo.png.json").string())["scene"]["obstacles"].get<size_t>(), n + 1);
}

TEST(StudioFiles, DroppedSceneOpensAndTheUnsavedGuardAsksFirst) {
  if (!haveXvfb()) GTEST_SKIP() << "xvfb-run is not installed";
  fs::path d = outDir();
  const std::string gap = std::string(LCNP_TEST_ASSETS) + "/environments/gap.json";
  nlohmann::json script = nlohmann::json::array({
      {{"action", "drop"}, {"files", {gap}}},  // clean: opens at once
      {{"action", "screenshot"}, {"file", (d / "drop-clean.png").string()}},
      {{"action", "place"}, {"shape", "square-2"}, {"x", 0.1}, {"y", 0.1}},
      {{"action", "drop"}, {"files", {kScene}}},  // modified: asks first
      {{"action", "screenshot"}, {"file", (d / "drop-asks.png").string()}},
      {{"action", "answer"}, {"button", "Cancel"}},
      {{"action", "screenshot"}, {"file", (d / "drop-cancelled.png").string()}},
      {{"action", "drop"}, {"files", {kScene}}},
      {{"action", "answer"}, {"button", "Discard"}},
      {{"action", "screenshot"}, {"file", (d / "drop-discarded.png").string()}},
  });
  RunResult r = run(kScene + " --frames 1 --script " + writeScript("drop.json", script));
  ASSERT_EQ(r.code, 0) << r.out;
  auto file = [](const nlohmann::json& g) { return fs::path(g["scene"]["file"].get<std::string>()).filename().string(); };
  nlohmann::json g = loadJson((d / "drop-clean.png.json").string());
  EXPECT_EQ(file(g), "gap.json");
  EXPECT_EQ(g["modal"], "");
  g = loadJson((d / "drop-asks.png.json").string());
  EXPECT_EQ(g["modal"], "Unsaved changes");
  EXPECT_EQ(file(g), "gap.json");
  EXPECT_TRUE(g["scene"]["dirty"].get<bool>());
  // the modal is drawn: a dimmed background (ImGui's modal dim) over the views
  g = loadJson((d / "drop-cancelled.png.json").string());
  EXPECT_EQ(g["modal"], "");
  EXPECT_EQ(file(g), "gap.json");
  EXPECT_TRUE(g["scene"]["dirty"].get<bool>());
  g = loadJson((d / "drop-discarded.png.json").string());
  EXPECT_EQ(file(g), "peg-in-hole.json");
  EXPECT_FALSE(g["scene"]["dirty"].get<bool>());
}
