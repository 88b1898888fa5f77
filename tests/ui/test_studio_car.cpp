// lcnp-studio's car domain (§4.3, docs/car.md, issue #10) under Xvfb: a car scene given on the
// command line opens in the car view; Plan & track shows the figures, the backchained path in two
// colours with its reversals, and the tracked car the scrubber moves; switching car → pushing →
// car brings the pushing views back; the car parameters reach the run; bad car files are refused.
#include "core/scene/scene_io.h"
#include "tests/ui/ui_util.h"
#include "ui/car_palette.h"

#include <gtest/gtest.h>

using namespace uitest;
namespace carpal = lcnp::ui::carpal;

namespace {

const std::string kCarScene = std::string(LCNP_TEST_ASSETS) + "/car/parallel-park.json";

Pose2 poseOf(const nlohmann::json& a) {  // [x, y, θ°] or {"x", "y", "theta_deg"}
  if (a.is_array()) return {a[0].get<double>(), a[1].get<double>(), degToRad(a[2].get<double>())};
  return {a["x"].get<double>(), a["y"].get<double>(), degToRad(a["theta_deg"].get<double>())};
}

// the car body (docs/car.md: rectangle, reference point at the rear axle) at a pose
Polygon carBody(const nlohmann::json& car, const Pose2& q) {
  const double len = car["length"], wid = car["width"], rear = car["rear_overhang"];
  Polygon p{{{-rear, -wid / 2}, {len - rear, -wid / 2}, {len - rear, wid / 2}, {-rear, wid / 2}}, {}};
  return transformed(p, q);
}

// fraction of points along the outline (every 3 px) whose pixel is within tol of the colour
double outlineMatch(const Image& im, const ViewMap& m, const Polygon& p, Rgba c, int tol) {
  int n = 0, ok = 0;
  const Loop& l = p.outer;
  for (size_t i = 0; i < l.size(); ++i) {
    const Vec2 a = l[i], b = l[(i + 1) % l.size()];
    const int steps = std::max(1, int(norm(b - a) * m.scale / 3));
    for (int s = 0; s < steps; ++s) {
      const Vec2 q = a + (b - a) * (double(s) / steps);
      ++n;
      // the 2.5 px outline: its best pixel of a 3×3 neighbourhood
      bool hit = false;
      for (int dx = -1; dx <= 1 && !hit; ++dx)
        for (int dy = -1; dy <= 1 && !hit; ++dy) hit = near(im.at(m.px(q.x) + dx, m.py(q.y) + dy), c, tol);
      ok += hit;
    }
  }
  return n ? double(ok) / n : 0.0;
}

// for each stretch of the drawn path, the fraction of its segment midpoints showing its colour
void checkStretchColours(const Image& im, const ViewMap& m, const nlohmann::json& car) {
  int checked = 0;
  for (const auto& st : car["stretches"]) {
    const Rgba c = st["forward"].get<bool>() ? carpal::kForward : carpal::kBackward;
    const auto& pts = st["points"];
    int n = 0, ok = 0;
    for (size_t i = 0; i + 1 < pts.size(); ++i) {
      const Vec2 a{pts[i][0].get<double>(), pts[i][1].get<double>()}, b{pts[i + 1][0].get<double>(), pts[i + 1][1].get<double>()};
      if (norm(b - a) * m.scale < 6) continue;  // too short to sample clear of its ends
      const Vec2 q = (a + b) * 0.5;
      bool near_reversal = false;  // the reversal marks sit on top of the path
      for (const auto& r : car["reversal_points"])
        near_reversal = near_reversal || norm(q - Vec2{r[0].get<double>(), r[1].get<double>()}) * m.scale < 10;
      if (near_reversal) continue;
      ++n;
      ok += near(im.at(m.px(q.x), m.py(q.y)), c, 45);
    }
    if (n < 3) continue;
    ++checked;
    EXPECT_GE(double(ok) / n, 0.7) << (st["forward"].get<bool>() ? "forward" : "backward") << " stretch of " << pts.size()
                                   << " points: " << ok << " of " << n << " midpoints in its colour";
  }
  EXPECT_GE(checked, 1) << "no stretch long enough to check";
}

} // namespace

TEST(StudioCar, CommandLineCarScenePlanAndTrackShowsFiguresPathAndTrackedCar) {
  if (!haveXvfb()) GTEST_SKIP() << "xvfb-run is not installed";
  fs::path d = outDir();
  nlohmann::json script = nlohmann::json::array({
      {{"action", "screenshot"}, {"file", (d / "car-open.png").string()}},
      {{"action", "car_run"}, {"timeout_s", 120}},
      {{"action", "screenshot"}, {"file", (d / "car-run.png").string()}},
      {{"action", "show"}, {"what", "car_track"}, {"on", false}},
      {{"action", "screenshot"}, {"file", (d / "car-path.png").string()}},
      {{"action", "show"}, {"what", "car_track"}, {"on", true}},
      {{"action", "car_scrub"}, {"pose", 0}},
      {{"action", "screenshot"}, {"file", (d / "car-scrub0.png").string()}},
      {{"action", "key"}, {"key", "space"}},  // Space plays the tracked run from the scrubbed pose
      {{"action", "frames"}, {"n", 12}},
      {{"action", "screenshot"}, {"file", (d / "car-played.png").string()}},
  });
  // the scene by name, as a user types it
  RunResult r = run("parallel-park --frames 1 --script " + writeScript("car-run.json", script));
  ASSERT_EQ(r.code, 0) << r.out;

  // before the run: the car view alone, no figures, the pushing views hidden
  nlohmann::json g0 = loadJson((d / "car-open.png.json").string());
  EXPECT_EQ(g0["domain"], "car");
  EXPECT_TRUE(g0["car"]["view"]["visible"].get<bool>());
  EXPECT_FALSE(g0["table"]["visible"].get<bool>());
  EXPECT_FALSE(g0["slice"]["visible"].get<bool>());
  EXPECT_FALSE(g0["facets"]["visible"].get<bool>());
  EXPECT_FALSE(g0["car"].contains("run"));
  EXPECT_EQ(g0["car"]["scene"]["name"], "parallel-park");
  EXPECT_EQ(g0["panel_tab"], "car");

  nlohmann::json g = loadJson((d / "car-run.png.json").string());
  ASSERT_TRUE(g["car"].contains("run")) << g["car"].dump();
  const nlohmann::json& run = g["car"]["run"];
  const bool ok = run["success"];
  // the status line reports the end of the run with the figures or the reason
  const std::string status = g["status_text"];
  EXPECT_EQ(status.rfind(ok ? "car: succeeded" : "car: failed", 0), 0u) << status;
  EXPECT_GT(run["k"].get<int>(), 0);
  EXPECT_GT(run["table_size"].get<int>(), 0);
  EXPECT_GT(run["plan_ms"].get<double>(), 0);
  ASSERT_TRUE(run["found"].get<bool>()) << "parallel-park has a path: " << run.dump();
  EXPECT_GT(run["path_length"].get<double>(), 1.0);
  EXPECT_GT(run["track"]["steps"].get<int>(), 0);
  // the drawing's stretches and reversal marks agree with the plan's own count
  EXPECT_EQ(g["car"]["stretches"].size(), size_t(run["reversals"].get<int>() + 1));
  EXPECT_EQ(g["car"]["reversal_points"].size(), size_t(run["reversals"].get<int>()));
  EXPECT_GT(g["car"]["outlines"].get<int>(), 2);

  // big enough to read, and the whole workspace in the view
  ViewMap m(g["car"]["view"]);
  const nlohmann::json& scene = g["car"]["scene"];
  EXPECT_GE(scene["car"]["length"].get<double>() * m.scale, 60.0) << "the car is drawn tiny";
  const auto ws = scene["workspace"];
  for (double x : {ws[0].get<double>(), ws[2].get<double>()})
    for (double y : {ws[1].get<double>(), ws[3].get<double>()}) {
      EXPECT_GE(m.px(x), m.ox - 1);
      EXPECT_LE(m.px(x), m.ox + m.sx + 1);
      EXPECT_GE(m.py(y), m.oy - 1);
      EXPECT_LE(m.py(y), m.oy + m.sy + 1);
    }

  Image run_im = loadPng((d / "car-run.png").string());
  ASSERT_GT(run_im.w, 0);
  // obstacles in their role's colour
  for (const auto& o : scene["obstacles"]) {
    Polygon p;
    for (const auto& v : o["polygon"]["outer"]) p.outer.push_back({v[0].get<double>(), v[1].get<double>()});
    int samples = 0;
    EXPECT_GE(interiorMatch(run_im, m, p, roleColour(Role::Obstacle), 12, &samples), 0.8) << o["id"];
    EXPECT_GT(samples, 50);
  }
  // the tracked car at the end of the run (the scrubber starts there), and at pose 0 after scrubbing
  const auto& tracked = run["tracked"];
  ASSERT_GE(tracked.size(), 2u);
  const Pose2 last = poseOf(tracked.back()), first = poseOf(tracked[0]);
  EXPECT_EQ(g["car"]["scrub"].get<int>(), int(tracked.size()) - 1);
  EXPECT_GE(outlineMatch(run_im, m, carBody(scene["car"], last), carpal::kTrack, 40), 0.7);

  nlohmann::json g2 = loadJson((d / "car-scrub0.png.json").string());
  EXPECT_EQ(g2["car"]["scrub"], 0);
  Image scrub_im = loadPng((d / "car-scrub0.png").string());
  EXPECT_GE(outlineMatch(scrub_im, m, carBody(scene["car"], first), carpal::kTrack, 40), 0.7);
  EXPECT_LT(outlineMatch(scrub_im, m, carBody(scene["car"], last), carpal::kTrack, 40), 0.4) << "the car did not move";

  nlohmann::json g4 = loadJson((d / "car-played.png.json").string());
  EXPECT_GT(g4["car"]["scrub"].get<int>(), 0) << "Space did not play the tracked run";

  // with the tracked run hidden: the path's stretches in the forward / backward colours
  nlohmann::json g3 = loadJson((d / "car-path.png.json").string());
  EXPECT_FALSE(g3["car"]["layers"]["track"].get<bool>());
  Image path_im = loadPng((d / "car-path.png").string());
  checkStretchColours(path_im, m, g3["car"]);
  for (const auto& rp : g3["car"]["reversal_points"])
    EXPECT_TRUE(near(path_im.at(m.px(rp[0].get<double>()), m.py(rp[1].get<double>())), carpal::kReversal, 40));
  // and no tracked car any more
  EXPECT_LT(outlineMatch(path_im, m, carBody(scene["car"], last), carpal::kTrack, 40), 0.3);
}

TEST(StudioCar, SwitchingCarToPushingToCarBringsThePushingViewsBack) {
  if (!haveXvfb()) GTEST_SKIP() << "xvfb-run is not installed";
  fs::path d = outDir();
  nlohmann::json script = nlohmann::json::array({
      {{"action", "car_run"}},
      {{"action", "screenshot"}, {"file", (d / "switch-car.png").string()}},
      {{"action", "load"}, {"file", kScene}},
      {{"action", "wait_cspace"}},
      {{"action", "plan"}},
      {{"action", "screenshot"}, {"file", (d / "switch-push.png").string()}},
      {{"action", "load"}, {"file", "garage"}},
      {{"action", "key"}, {"key", "o"}},  // the pushing run's keys do nothing harmful here
      {{"action", "key"}, {"key", "r"}},
      {{"action", "screenshot"}, {"file", (d / "switch-car2.png").string()}},
  });
  RunResult r = run(kCarScene + " --frames 1 --script " + writeScript("switch.json", script));
  ASSERT_EQ(r.code, 0) << r.out;

  nlohmann::json a = loadJson((d / "switch-car.png.json").string());
  EXPECT_EQ(a["domain"], "car");
  EXPECT_TRUE(a["car"].contains("run"));

  nlohmann::json b = loadJson((d / "switch-push.png.json").string());
  EXPECT_EQ(b["domain"], "push");
  EXPECT_FALSE(b["car"]["active"].get<bool>());
  EXPECT_TRUE(b["table"]["visible"].get<bool>());
  EXPECT_TRUE(b["slice"]["visible"].get<bool>());
  EXPECT_TRUE(b["facets"]["visible"].get<bool>());
  EXPECT_GT(b["facets"]["triangles"].get<int>(), 0);
  EXPECT_EQ(b["panel_tab"], "scene");
  ASSERT_TRUE(b.contains("path"));
  EXPECT_TRUE(b["path"]["found"].get<bool>());
  EXPECT_EQ(fs::path(b["scene"]["file"].get<std::string>()).filename(), "peg-in-hole.json");
  // the table view draws the pushing scene again (its obstacles in their colour)
  Image im = loadPng((d / "switch-push.png").string());
  ViewMap m(b["table"]);
  Scene s = loadScene(kScene);
  int checked = 0;
  for (const Obstacle& o : s.obstacles) {
    int samples = 0;
    const double f = interiorMatch(im, m, o.polygon, roleColour(Role::Obstacle), 12, &samples);
    if (samples < 30) continue;
    ++checked;
    EXPECT_GE(f, 0.8) << o.id;
  }
  EXPECT_GT(checked, 0);

  nlohmann::json c = loadJson((d / "switch-car2.png.json").string());
  EXPECT_EQ(c["domain"], "car");
  EXPECT_EQ(c["car"]["scene"]["name"], "garage");
  EXPECT_TRUE(c["car"]["view"]["visible"].get<bool>());
  EXPECT_FALSE(c["car"].contains("run")) << "the new car scene shows the old scene's run";
  EXPECT_FALSE(c["slice"]["visible"].get<bool>());
  EXPECT_NE(c["status_text"].get<std::string>().find("not applicable"), std::string::npos) << c["status_text"];
}

TEST(StudioCar, CarParametersReachTheRunAndTheShortcutPlansAndTracks) {
  if (!haveXvfb()) GTEST_SKIP() << "xvfb-run is not installed";
  fs::path d = outDir();
  nlohmann::json script = nlohmann::json::array({
      {{"action", "param"}, {"name", "car_rmax"}, {"value", 0}},
      {{"action", "param"}, {"name", "car_kmax"}, {"value", 99}, {"expect_error", true}},
      {{"action", "panel"}, {"tab", "params"}},
      {{"action", "screenshot"}, {"file", (d / "car-params.png").string()}},
      {{"action", "panel"}, {"tab", "car"}},
      {{"action", "key"}, {"key", "t"}},  // T: plan & track
      {{"action", "wait_idle"}},
      {{"action", "screenshot"}, {"file", (d / "car-rmax0.png").string()}},
  });
  RunResult r = run(kCarScene + " --frames 1 --script " + writeScript("car-params.json", script));
  ASSERT_EQ(r.code, 0) << r.out;
  nlohmann::json p = loadJson((d / "car-params.png.json").string());
  EXPECT_EQ(p["panel_tab"], "params");
  EXPECT_EQ(p["params"]["car_rmax"], 0);
  EXPECT_TRUE(p["param_errors"].contains("car_kmax"));
  EXPECT_EQ(p["params"]["car_kmax"], 3) << "a refused value changed the parameter";

  nlohmann::json g = loadJson((d / "car-rmax0.png.json").string());
  ASSERT_TRUE(g["car"].contains("run")) << "T did not plan: " << g["status_text"];
  const nlohmann::json& run = g["car"]["run"];
  // R_max = 0: a path found has no reversal (and the drawing one stretch, no reversal mark)
  if (run["found"].get<bool>()) {
    EXPECT_EQ(run["reversals"], 0);
    EXPECT_EQ(g["car"]["stretches"].size(), 1u);
    EXPECT_TRUE(g["car"]["reversal_points"].empty());
  } else {
    EXPECT_FALSE(run["success"].get<bool>());
    EXPECT_NE(g["status_text"].get<std::string>().find("car: failed"), std::string::npos) << g["status_text"];
  }
}

TEST(StudioCar, OpenDialogListsCarScenesAndBadInputIsRefused) {
  if (!haveXvfb()) GTEST_SKIP() << "xvfb-run is not installed";
  fs::path d = outDir();
  nlohmann::json script = nlohmann::json::array({
      {{"action", "key"}, {"key", "o"}, {"ctrl", true}},
      {{"action", "screenshot"}, {"file", (d / "car-open-dialog.png").string()}},
  });
  RunResult r = run(kScene + " --frames 1 --script " + writeScript("car-open-dialog.json", script));
  ASSERT_EQ(r.code, 0) << r.out;
  nlohmann::json g = loadJson((d / "car-open-dialog.png.json").string());
  EXPECT_EQ(g["modal"], "Open scene");
  bool env = false, car = false;
  for (const auto& c : g["open_choices"]) {
    env = env || c == "peg-in-hole";
    car = car || c == "car: parallel-park";
  }
  EXPECT_TRUE(env) << g["open_choices"];
  EXPECT_TRUE(car) << g["open_choices"];

  // a car scene file with a start in collision: exit 2 with the file and the reason, no window
  nlohmann::json bad = loadJson(kCarScene);
  ASSERT_TRUE(bad.is_object());
  bad["start"] = bad["goal"];
  bad["start"]["x"] = 4.5;  // inside the parked car behind
  const fs::path bad_file = d / "bad-car.json";
  std::ofstream(bad_file) << bad.dump(1);
  RunResult b = run(bad_file.string() + " --frames 1", /*xvfb=*/false);
  EXPECT_EQ(b.code, 2) << b.out;
  EXPECT_NE(b.out.find("bad-car.json"), std::string::npos) << b.out;

  // pushing-only script actions say so in a car scene instead of waiting for a C-space
  RunResult c = run(kCarScene + " --frames 1 --script " +
                    writeScript("car-step.json", nlohmann::json::array({{{"action", "step"}}})));
  EXPECT_EQ(c.code, 2) << c.out;
  EXPECT_NE(c.out.find("is for pushing scenes"), std::string::npos) << c.out;
  // and a pushing run log does not replay over a car scene
  RunResult l = run(kCarScene + " --frames 1 --script " +
                    writeScript("car-log.json", nlohmann::json::array({{{"action", "load_run_log"},
                                                                        {"file", (d / "any-run.jsonl").string()}}})));
  EXPECT_EQ(l.code, 2) << l.out;
  EXPECT_NE(l.out.find("this is a car scene"), std::string::npos) << l.out;
}

TEST(StudioCar, PathsPlannedAnewWhereTrackingStalledAreDrawnWithTheTrackedRun) {
  if (!haveXvfb()) GTEST_SKIP() << "xvfb-run is not installed";
  fs::path d = outDir();
  // this seed's noise pushes the car off the manoeuvre into the bay: tracking plans again
  nlohmann::json script = nlohmann::json::array({
      {{"action", "param"}, {"name", "seed"}, {"value", 10}},
      {{"action", "car_run"}, {"timeout_s", 120}},
      {{"action", "screenshot"}, {"file", (d / "car-replanned.png").string()}},
      {{"action", "show"}, {"what", "car_track"}, {"on", false}},
      {{"action", "screenshot"}, {"file", (d / "car-replanned-hidden.png").string()}},
  });
  RunResult r = run(std::string(LCNP_TEST_ASSETS) + "/car/perpendicular-bay.json --frames 1 --script " +
                    writeScript("car-replanned.json", script));
  ASSERT_EQ(r.code, 0) << r.out;
  nlohmann::json g = loadJson((d / "car-replanned.png.json").string());
  ASSERT_TRUE(g["car"].contains("run")) << g["car"].dump();
  const nlohmann::json& run = g["car"]["run"];
  const int replans = run["track"]["replans"];
  ASSERT_GE(replans, 1) << "seed 10 on perpendicular-bay re-plans (the noise is seeded)";
  ASSERT_EQ(run["replanned"].size(), size_t(replans));
  ViewMap m(g["car"]["view"]);
  // the tracked car at the end of the run is drawn over the paths' ends
  const Polygon car_at_end = carBody(g["car"]["scene"]["car"], poseOf(run["tracked"].back()));
  // points along each new path: the 4 px line in its colour (best pixel of a 5×5 neighbourhood, the
  // 1.5 px tracked run may lie on top of it)
  auto shown = [&](const Image& im) {
    int n = 0, ok = 0;
    for (const auto& path : run["replanned"])
      for (const auto& pose : path) {
        const Pose2 q = poseOf(pose);
        if (pointInPolygon(car_at_end, {q.x, q.y})) continue;
        ++n;
        bool hit = false;
        for (int dx = -2; dx <= 2 && !hit; ++dx)
          for (int dy = -2; dy <= 2 && !hit; ++dy) hit = near(im.at(m.px(q.x) + dx, m.py(q.y) + dy), carpal::kReplanned, 40);
        ok += hit;
      }
    EXPECT_GT(n, 5);
    return n ? double(ok) / n : 0.0;
  };
  EXPECT_GE(shown(loadPng((d / "car-replanned.png").string())), 0.8);
  EXPECT_LT(shown(loadPng((d / "car-replanned-hidden.png").string())), 0.2) << "hidden with the tracked run";
}
