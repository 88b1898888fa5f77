// lcnp-studio under Xvfb in scripted mode: screenshots of the table/editor, the slice and the facet
// views checked pixel by pixel against what the scene and the C-space say should be there; the
// script and error contract; editing, undo/redo and save; settings persistence; the frame rate.
#include "core/cspace/cspace.h"
#include "core/scene/scene_io.h"
#include "core/view/palette.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <stb_image.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "tests/ui/ui_util.h"

using namespace uitest;

namespace {

// One scripted run makes the screenshots that several tests look at.
class StudioShots : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!haveXvfb()) return;
    fs::path d = outDir();
    nlohmann::json script = nlohmann::json::array({
        {{"action", "wait_cspace"}},
        {{"action", "plan"}, {"search", "bfs"}},
        {{"action", "select_view"}, {"view", "table"}},
        {{"action", "screenshot"}, {"file", (d / "table.png").string()}},
        {{"action", "select_view"}, {"view", "slice"}},
        {{"action", "set_theta"}, {"deg", 90}},
        {{"action", "screenshot"}, {"file", (d / "slice-90.png").string()}},
        {{"action", "set_theta"}, {"deg", 0}},
        {{"action", "screenshot"}, {"file", (d / "slice-0.png").string()}},
        {{"action", "select_view"}, {"view", "facets"}},
        {{"action", "set_theta"}, {"deg", 120}},
        {{"action", "show"}, {"what", "plane"}, {"on", false}},
        {{"action", "show"}, {"what", "cutaway"}, {"on", false}},
        {{"action", "screenshot"}, {"file", (d / "facets.png").string()}},
        {{"action", "show"}, {"what", "plane"}, {"on", true}},
        {{"action", "show"}, {"what", "cutaway"}, {"on", true}},
        {{"action", "screenshot"}, {"file", (d / "facets-plane.png").string()}},
        {{"action", "select_view"}, {"view", "tiled"}},
        {{"action", "show"}, {"what", "help"}, {"on", false}},
    });
    run_ = run(kScene + " --window-size 1280x800 --frames 3 --screenshot " + (d / "tiled.png").string() +
               " --script " + writeScript("shots.json", script));
  }
  void SetUp() override {
    if (!haveXvfb()) GTEST_SKIP() << "xvfb-run is not installed: GUI tests skipped";
    ASSERT_EQ(run_.code, 0) << run_.out;
  }
  static RunResult run_;
};
RunResult StudioShots::run_;

Scene scene() { return loadScene(kScene); }

} // namespace

TEST_F(StudioShots, TableViewShowsObstaclesObjectTableAndPath) {
  Image im = loadPng((outDir() / "table.png").string());
  ASSERT_EQ(im.w, 1280);
  ASSERT_EQ(im.h, 800);
  nlohmann::json g = loadJson((outDir() / "table.png.json").string());
  ASSERT_TRUE(g["table"]["visible"].get<bool>());
  ViewMap m(g["table"]);
  Scene s = scene();
  for (const Obstacle& o : s.obstacles) {
    int n = 0;
    double f = interiorMatch(im, m, o.polygon, roleColour(Role::Obstacle), 6, &n);
    if (n < 10) continue;  // the thin border walls have no interior clear of their outline
    EXPECT_GT(f, 0.75) << o.id << " (" << n << " samples)";
  }
  // the shown task's object at its start
  const Task& t = s.tasks[0];
  int n = 0;
  double f = interiorMatch(im, m, transformed(s.findObject(t.object)->polygon, t.start), roleColour(Role::Object), 6, &n);
  EXPECT_GT(n, 20);
  EXPECT_GT(f, 0.6);
  // bare table between the inch lines is table-coloured
  int free_n = 0, free_ok = 0;
  for (double x = 0.0127; x < s.workspace.xmax; x += 0.0254)
    for (double y = 0.0127; y < s.workspace.ymax; y += 0.0254) {
      bool covered = false;
      for (const Obstacle& o : s.obstacles) covered = covered || boundaryDistance(o.polygon, {x, y}) < 0.008 ||
                                                     pointInPolygon(o.polygon, {x, y});
      for (const Task& tk : s.tasks) {
        const Polygon& op = s.findObject(tk.object)->polygon;
        for (const Pose2& p : {tk.start, tk.goal})
          covered = covered || pointInPolygon(transformed(op, p), {x, y}) || std::hypot(x - p.x, y - p.y) < 0.06;
      }
      if (covered) continue;
      ++free_n;
      free_ok += near(im.at(m.px(x), m.py(y)), roleColour(Role::Table), 4);
    }
  EXPECT_GT(free_n, 50);
  EXPECT_GT(double(free_ok) / free_n, 0.8);
  // the planned path: its colour along every segment
  ASSERT_TRUE(g.contains("path"));
  ASSERT_TRUE(g["path"]["found"].get<bool>());
  const auto& w = g["path"]["waypoints"];
  ASSERT_GE(w.size(), 2u);
  int seg_ok = 0, seg_n = 0;
  for (size_t i = 1; i < w.size(); ++i) {
    double x0 = w[i - 1][0], y0 = w[i - 1][1], x1 = w[i][0], y1 = w[i][1];
    if (std::hypot(x1 - x0, y1 - y0) * m.scale < 12) continue;  // too short to sample clear of the dots
    ++seg_n;
    seg_ok += near(im.at(m.px((x0 + x1) / 2), m.py((y0 + y1) / 2)), roleColour(Role::Path), 40);
  }
  EXPECT_GT(seg_n, 0);
  EXPECT_GE(double(seg_ok) / seg_n, 0.75) << seg_ok << " of " << seg_n;
}

TEST_F(StudioShots, SliceViewShowsTheGridOccupancy) {
  Scene s = scene();
  const Task& t = s.tasks[0];
  const Polygon& obj = s.findObject(t.object)->polygon;
  std::vector<Polygon> obs = obstaclePolygons(s.obstacles);
  GridSpec spec{s.grid.nx, s.grid.ny, s.grid.nt, s.workspace};
  OccupancyGrid grid = buildOccupancy(obj, obs, spec);
  Image im = loadPng((outDir() / "slice-90.png").string());
  nlohmann::json g = loadJson((outDir() / "slice-90.png.json").string());
  ASSERT_TRUE(g["slice"]["visible"].get<bool>());
  const int k = g["slice"]["k"];
  EXPECT_EQ(k, spec.sliceOf(degToRad(90)));
  ViewMap m(g["slice"]);
  int n[2] = {0, 0}, ok[2] = {0, 0};
  for (int j = 1; j + 1 < spec.ny; ++j)
    for (int i = 1; i + 1 < spec.nx; ++i) {
      const bool occ = grid.occupied({i, j, k});
      bool uniform = true;  // cells inside a uniform patch, clear of the boundary lines drawn on top
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) uniform = uniform && grid.occupied({i + di, j + dj, k}) == occ;
      if (!uniform) continue;
      Pose2 c = spec.cellCentre({i, j, k});
      ++n[occ];
      ok[occ] += near(im.at(m.px(c.x), m.py(c.y)), roleColour(occ ? Role::OccupiedCell : Role::FreeCell), 3);
    }
  ASSERT_GT(n[0], 500);
  ASSERT_GT(n[1], 500);
  EXPECT_GT(double(ok[0]) / n[0], 0.9) << ok[0] << " of " << n[0] << " free cells";
  EXPECT_GT(double(ok[1]) / n[1], 0.9) << ok[1] << " of " << n[1] << " occupied cells";
  // the exact boundary is drawn: its colour appears in the picture
  int red = 0;
  for (int y = 0; y < im.h; y += 1)
    for (int x = 0; x < im.w; x += 1) red += near(im.at(x, y), roleColour(Role::CObstacleBoundary), 30);
  EXPECT_GT(red, 200);
}

TEST_F(StudioShots, SliceViewMarksTheCurrentCell) {
  Scene s = scene();
  GridSpec spec{s.grid.nx, s.grid.ny, s.grid.nt, s.workspace};
  Image im = loadPng((outDir() / "slice-0.png").string());
  nlohmann::json g = loadJson((outDir() / "slice-0.png.json").string());
  ViewMap m(g["slice"]);
  auto cell = spec.cellOf(s.tasks[0].start);
  ASSERT_TRUE(cell);
  ASSERT_EQ(g["slice"]["k"].get<int>(), cell->k);
  Pose2 c = spec.cellCentre(*cell);
  EXPECT_TRUE(near(im.at(m.px(c.x), m.py(c.y)), roleColour(Role::CurrentCell), 10));
  // the ring around it: current-cell colour 14 px away on the left and the right
  EXPECT_TRUE(near(im.at(m.px(c.x) - 14, m.py(c.y)), roleColour(Role::CurrentCell), 60) ||
              near(im.at(m.px(c.x) - 13, m.py(c.y)), roleColour(Role::CurrentCell), 60));
}

TEST_F(StudioShots, FacetViewHasShadedFacetsInTheMiddle) {
  Image im = loadPng((outDir() / "facets.png").string());
  nlohmann::json g = loadJson((outDir() / "facets.png.json").string());
  ASSERT_TRUE(g["facets"]["visible"].get<bool>());
  EXPECT_GT(g["facets"]["triangles"].get<int>(), 100);
  const double ox = g["facets"]["origin"][0], oy = g["facets"]["origin"][1];
  const double w = g["facets"]["size"][0], h = g["facets"]["size"][1];
  int total = 0, shaded = 0;
  std::vector<bool> shades(256, false);
  for (double y = oy + h * 0.3; y < oy + h * 0.7; y += 2)
    for (double x = ox + w * 0.3; x < ox + w * 0.7; x += 2) {
      auto p = im.at(x, y);
      ++total;
      const bool bg = std::abs(p[0] - 33) <= 3 && std::abs(p[1] - 36) <= 3 && std::abs(p[2] - 43) <= 3;
      if (!bg && p[2] > p[0]) {  // the facets are blue, lit to varying shades
        ++shaded;
        shades[size_t(p[2])] = true;
      }
    }
  EXPECT_GT(double(shaded) / total, 0.3) << shaded << " of " << total;
  int distinct = 0;
  for (bool b : shades) distinct += b;
  EXPECT_GE(distinct, 20) << "flat colour: no Lambert shading?";
  // with the slice plane (and the facets above it cut away) the middle turns the plane's yellow
  Image pl = loadPng((outDir() / "facets-plane.png").string());
  auto yellowish = [&](const Image& img) {
    int k = 0, n = 0;
    for (double y = oy + h * 0.4; y < oy + h * 0.6; y += 2)
      for (double x = ox + w * 0.4; x < ox + w * 0.6; x += 2, ++n) {
        auto p = img.at(x, y);
        k += p[0] > p[2] + 10;
      }
    return double(k) / n;
  };
  EXPECT_LT(yellowish(im), 0.05);
  EXPECT_GT(yellowish(pl), 0.3);
}

TEST_F(StudioShots, TiledLayoutShowsAllThreeViews) {
  nlohmann::json g = loadJson((outDir() / "tiled.png").string() + ".json");
  EXPECT_TRUE(g["table"]["visible"].get<bool>());
  EXPECT_TRUE(g["slice"]["visible"].get<bool>());
  EXPECT_TRUE(g["facets"]["visible"].get<bool>());
  EXPECT_EQ(g["layout"], "tiled");
}

TEST(StudioCli, UnknownScriptActionExitsTwoBeforeAnyWindow) {
  std::string sc = writeScript("bad.json", nlohmann::json::array({{{"action", "wait_cspace"}}, {{"action", "fly"}}}));
  RunResult r = run(kScene + " --frames 1 --script " + sc, false, "env -u DISPLAY");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("unknown action \"fly\""), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("/1/action"), std::string::npos) << r.out;
}

TEST(StudioCli, BadArgumentsAndScenesExitTwo) {
  EXPECT_EQ(run("--window-size big", false).code, 2);
  EXPECT_EQ(run("--no-such-flag", false).code, 2);
  RunResult r = run("/nonexistent/scene.json --frames 1", false);
  EXPECT_EQ(r.code, 2) << r.out;
  fs::path bad = outDir() / "broken-scene.json";
  std::ofstream(bad) << "{\"format\": \"lcnp-scene/1\", \"obstacles\": [";
  r = run(bad.string() + " --frames 1", false);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("broken-scene.json"), std::string::npos) << r.out;
}

TEST(StudioCli, NoDisplaySaysWhyAndFails) {
  RunResult r = run(kScene + " --frames 1", false, "env -u DISPLAY -u WAYLAND_DISPLAY");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find("cannot open a window"), std::string::npos) << r.out;
}

TEST(StudioCli, InteractiveStartWithoutDisplayServesTheWebClient) {
  // No window can open: the studio hands over to `lcnp serve` and prints its URL; timeout stops it.
  if (!fs::exists(fs::path(kStudio).parent_path().parent_path() / "app" / "lcnp"))
    GTEST_SKIP() << "the lcnp executable is not built in this tree";
  RunResult r = run(kScene + " --port 0", false, "env -u DISPLAY -u WAYLAND_DISPLAY timeout -s TERM 6");
  EXPECT_NE(r.out.find("serving the web client instead"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("LCNP Studio web client: http://127.0.0.1:"), std::string::npos) << r.out;
}

TEST(StudioEditor, PlaceDuplicateDeleteUndoRedoMoveAndSave) {
  if (!haveXvfb()) GTEST_SKIP() << "xvfb-run is not installed";
  fs::path saved = outDir() / "edited-scene.json";
  fs::remove(saved);
  fs::path shot = outDir() / "editor.png";
  nlohmann::json script = nlohmann::json::array({
      {{"action", "select_view"}, {"view", "editor"}},
      {{"action", "place"}, {"shape", "square-2"}, {"x", 0.08}, {"y", 0.1}},     // +1, selected
      {{"action", "duplicate"}},                                                 // +2
      {{"action", "delete"}},                                                    // +1
      {{"action", "undo"}},                                                      // +2
      {{"action", "undo"}},                                                      // +1
      {{"action", "redo"}},                                                      // +2
      {{"action", "move"}, {"id", "peg"}, {"x", 0.15}, {"y", 0.2}, {"theta_deg", 30}},
      {{"action", "move"}, {"id", "block-middle"}, {"x", 0.3}, {"y", 0.2}},
      {{"action", "wall"}, {"from", {0.05, 0.3}}, {"to", {0.15, 0.3}}},           // +3
      {{"action", "select"}, {"id", "square-2-1"}},
      {{"action", "screenshot"}, {"file", shot.string()}},
      {{"action", "save"}, {"file", saved.string()}},
  });
  RunResult r = run(kScene + " --frames 1 --script " + writeScript("edit.json", script));
  ASSERT_EQ(r.code, 0) << r.out;
  Scene before = scene();
  Scene after = loadScene(saved.string());
  ASSERT_EQ(after.obstacles.size(), before.obstacles.size() + 3);
  const Obstacle* placed = nullptr;
  const Obstacle* copy = nullptr;
  const Obstacle* wall = nullptr;
  const Obstacle* middle = nullptr;
  for (const Obstacle& o : after.obstacles) {
    if (o.id == "square-2-1") placed = &o;
    if (o.id == "square-2-2") copy = &o;
    if (o.wall && o.id.rfind("wall-", 0) == 0) wall = &o;
    if (o.id == "block-middle") middle = &o;
  }
  ASSERT_TRUE(placed && copy && wall && middle);
  Vec2 c = areaCentroid(placed->polygon), cc = areaCentroid(copy->polygon);
  EXPECT_NEAR(c.x, 0.08, 1e-6);
  EXPECT_NEAR(c.y, 0.1, 1e-6);
  EXPECT_NEAR(cc.x - c.x, 0.0254, 1e-6);  // the duplicate sits one inch right and up
  EXPECT_NEAR(cc.y - c.y, 0.0254, 1e-6);
  EXPECT_NEAR(areaCentroid(middle->polygon).x, 0.3, 1e-6);
  EXPECT_NEAR(wall->wall->from.x, 0.05, 1e-9);
  const Task* t = after.findTask("insert");
  ASSERT_TRUE(t);
  EXPECT_NEAR(t->start.x, 0.15, 1e-9);
  EXPECT_NEAR(t->start.y, 0.2, 1e-9);
  EXPECT_NEAR(radToDeg(t->start.theta), 30, 1e-6);
  // the picture: the placed square in the selection colour, the moved block where it went
  Image im = loadPng(shot.string());
  nlohmann::json g = loadJson(shot.string() + ".json");
  EXPECT_TRUE(g["scene"]["dirty"].get<bool>());
  ViewMap m(g["table"]);
  // (its duplicate, one inch right and up, covers a quarter of it: at most 3/4 shows)
  EXPECT_GT(interiorMatch(im, m, placed->polygon, roleColour(Role::SelectedObject), 6, nullptr), 0.68);
  EXPECT_GT(interiorMatch(im, m, middle->polygon, roleColour(Role::Obstacle), 6, nullptr), 0.75);
}

TEST(StudioSettings, LayoutAndThetaPersistBetweenRuns) {
  if (!haveXvfb()) GTEST_SKIP() << "xvfb-run is not installed";
  fs::path cfg = outDir() / "config";
  fs::remove_all(cfg);
  fs::create_directories(cfg);
  const std::string env = "env XDG_CONFIG_HOME=" + cfg.string();
  std::string sc = writeScript("persist.json", nlohmann::json::array({{{"action", "select_view"}, {"view", "slice"}},
                                                                      {{"action", "set_theta"}, {"deg", 42}}}));
  RunResult r = run(kScene + " --persist --frames 2 --script " + sc, true, env);
  ASSERT_EQ(r.code, 0) << r.out;
  nlohmann::json s = loadJson((cfg / "lcnp-studio" / "settings.json").string());
  ASSERT_TRUE(s.is_object());
  EXPECT_EQ(s["layout"], "slice");
  EXPECT_NEAR(s["theta_deg"].get<double>(), 42, 1e-9);
  EXPECT_TRUE(fs::exists(cfg / "lcnp-studio" / "imgui.ini"));
  // a second run without a script starts from them
  fs::path shot = outDir() / "persisted.png";
  r = run(kScene + " --persist --frames 3 --screenshot " + shot.string(), true, env);
  ASSERT_EQ(r.code, 0) << r.out;
  nlohmann::json g = loadJson(shot.string() + ".json");
  EXPECT_EQ(g["layout"], "slice");
  EXPECT_EQ(g["slice"]["k"].get<int>(), int(std::lround(42.0 / 360 * 60)) % 60);
}

TEST(StudioPerformance, FramesPerSecondWithFacetsShown) {
  if (!haveXvfb()) GTEST_SKIP() << "xvfb-run is not installed";
  for (const char* spin : {"0", "1"}) {
    std::string sc = writeScript(std::string("fps-") + spin + ".json",
                                 nlohmann::json::array({{{"action", "wait_cspace"}},
                                                        {{"action", "select_view"}, {"view", "tiled"}},
                                                        {{"action", "camera"}, {"spin_deg", std::atof(spin)}}}));
    RunResult r = run(kScene + " --window-size 1280x800 --frames 120 --fps --script " + sc);
    ASSERT_EQ(r.code, 0) << r.out;
    auto at = r.out.find("fps ");
    ASSERT_NE(at, std::string::npos) << r.out;
    double fps = std::atof(r.out.c_str() + at + 4);
    std::printf("[ fps ] tiled 1280x800, facets shown, camera %s: %s", *spin == '0' ? "still" : "orbiting 1°/frame",
                r.out.substr(r.out.find("lcnp-studio: fps")).c_str());
    std::FILE* la = std::fopen("/proc/loadavg", "r");
    if (la) {
      char buf[64] = {0};
      if (std::fgets(buf, sizeof buf, la)) std::printf("[ fps ] load average: %s", buf);
      std::fclose(la);
    }
    // ≥ 60 on a quiet machine (see docs/studio.md); the floor only catches a broken renderer on a loaded one
    EXPECT_GT(fps, 5.0);
  }
}

TEST(StudioRun, MidRunContextHighlightInSliceAndTable) {
  if (!haveXvfb()) GTEST_SKIP() << "xvfb-run is not installed";
  fs::path d = outDir();
  nlohmann::json script = nlohmann::json::array({
      {{"action", "wait_cspace"}},
      {{"action", "plan"}},
      {{"action", "step"}, {"n", 6}},
      {{"action", "select_view"}, {"view", "slice"}},
      {{"action", "frames"}, {"n", 1}},  // the slice follows the state's cell
      {{"action", "zoom"}, {"view", "slice"}, {"centre", "cell"}, {"scale", 12000}},
      {{"action", "screenshot"}, {"file", (d / "run-slice.png").string()}},
      {{"action", "select_view"}, {"view", "table"}},
      {{"action", "zoom"}, {"view", "table"}, {"centre", "cell"}, {"scale", 5000}},
      {{"action", "screenshot"}, {"file", (d / "run-table.png").string()}},
      {{"action", "select_view"}, {"view", "tiled"}},
      {{"action", "fit"}},
  });
  RunResult r = run(kScene + " --frames 3 --screenshot " + (d / "run-tiled.png").string() + " --script " +
                    writeScript("run.json", script));
  ASSERT_EQ(r.code, 0) << r.out;
  Scene s = scene();
  GridSpec spec{s.grid.nx, s.grid.ny, s.grid.nt, s.workspace};

  // slice: the current cell filled, each in-slice neighbour outlined in free/occupied colour
  nlohmann::json g = loadJson((d / "run-slice.png.json").string());
  ASSERT_TRUE(g.contains("run")) << g.dump();
  const auto& run = g["run"];
  EXPECT_EQ(run["pushes"].get<int>(), 6);
  Cell c{run["cell"][0], run["cell"][1], run["cell"][2]};
  EXPECT_EQ(g["slice"]["k"].get<int>(), c.k);
  Image im = loadPng((d / "run-slice.png").string());
  ViewMap m(g["slice"]);
  Pose2 cc = spec.cellCentre(c);
  EXPECT_TRUE(near(im.at(m.px(cc.x), m.py(cc.y)), roleColour(Role::CurrentCell), 8));
  int bits = 0;
  for (int dir = 0; dir < 6; ++dir) {
    const auto& nb = run["neighbours"][size_t(dir)];
    Cell n{nb["cell"][0], nb["cell"][1], nb["cell"][2]};
    EXPECT_EQ(n, spec.neighbour(c, dir));
    if (nb["occupied"].get<bool>()) bits |= 1 << dir;
    if (dir >= 4) continue;  // ±θ live in other slices
    // the neighbour's far edge (its near edge is covered by the current cell)
    Pose2 nc = spec.cellCentre(n);
    double x = m.px(nc.x), y = m.py(nc.y);
    const double half = 0.5 * spec.dx() * m.scale - 1.0;
    if (dir == 0) x += half;
    if (dir == 1) x -= half;
    if (dir == 2) y -= half;
    if (dir == 3) y += half;
    Role want = nb["occupied"].get<bool>() ? Role::NeighbourOccupied : Role::NeighbourFree;
    EXPECT_TRUE(near(im.at(x, y), roleColour(want), 40)) << "neighbour " << dir;
  }
  EXPECT_EQ(bits, run["context"].get<int>());

  // table: the object at its true pose, the sensing ball and the push drawn
  g = loadJson((d / "run-table.png.json").string());
  im = loadPng((d / "run-table.png").string());
  ViewMap t(g["table"]);
  const auto& tr = g["run"]["true"];
  Pose2 truth{tr[0], tr[1], tr[2]};
  EXPECT_GT(interiorMatch(im, t, transformed(s.findObject("peg")->polygon, truth), roleColour(Role::Object), 30, nullptr), 0.5);
  const auto& pu = g["run"]["push"];
  double mx = double(pu[0]) + 0.5 * double(pu[2]), my = double(pu[1]) + 0.5 * double(pu[3]);
  EXPECT_TRUE(near(im.at(t.px(mx), t.py(my)), roleColour(Role::Push), 60));
}

// The table view's geometry (its sidecar's "table") when the studio opens the default scene; null
// when the studio failed.
static nlohmann::json tableGeometry(const std::string& name) {
  const fs::path probe = outDir() / (name + ".png");
  const RunResult r = run(kScene + " --frames 3 --screenshot " + probe.string() + " --script " +
                          writeScript(name + ".json", nlohmann::json::array({{{"action", "select_view"}, {"view", "table"}}})));
  EXPECT_EQ(r.code, 0) << r.out;
  return r.code == 0 ? loadJson(probe.string() + ".json")["table"] : nlohmann::json();
}

static const Obstacle* obstacleIn(const Scene& s, const std::string& id) {
  for (const Obstacle& o : s.obstacles)
    if (o.id == id) return &o;
  return nullptr;
}

// The table view, then the mouse pressed at (gx, gy) and moved 60 px right and 40 px up in two
// steps, still down.
static nlohmann::json grabAndDrag(double gx, double gy) {
  return nlohmann::json::array({
      {{"action", "select_view"}, {"view", "table"}},
      {{"action", "frames"}, {"n", 2}},
      {{"action", "mouse"}, {"x", gx}, {"y", gy}, {"down", false}},
      {{"action", "mouse"}, {"down", true}},
      {{"action", "mouse"}, {"x", gx + 30}, {"y", gy - 20}},
      {{"action", "mouse"}, {"x", gx + 60}, {"y", gy - 40}},
  });
}

TEST(StudioEditor, MouseDragMovesAndWheelTurnsTheSelection) {
  if (!haveXvfb()) GTEST_SKIP() << "xvfb-run is not installed";
  fs::path d = outDir();
  // where the table view puts things at this window size
  const nlohmann::json table = tableGeometry("mouse-probe");
  ASSERT_FALSE(table.is_null());
  ViewMap m(table);
  Scene before = scene();
  const Obstacle* block = obstacleIn(before, "block-middle");
  ASSERT_TRUE(block);
  const Vec2 c0 = areaCentroid(block->polygon);
  // grab a point of the block off its centre (the label sits there), drag 60 px right and 40 px up
  const double gx = m.px(c0.x) + 6, gy = m.py(c0.y) + 15;
  fs::path saved = d / "mouse-edited.json";
  fs::remove(saved);
  nlohmann::json script = grabAndDrag(gx, gy);
  for (const nlohmann::json& a : nlohmann::json::array({
           {{"action", "mouse"}, {"down", false}},
           {{"action", "mouse"}, {"wheel", 2}},  // over the selected block: turn it 2 × 5°
           {{"action", "save"}, {"file", saved.string()}},
       }))
    script.push_back(a);
  RunResult r = run(kScene + " --frames 1 --script " + writeScript("mouse.json", script));
  ASSERT_EQ(r.code, 0) << r.out;
  Scene after = loadScene(saved.string());
  const Obstacle* moved = obstacleIn(after, "block-middle");
  ASSERT_TRUE(moved);
  const Vec2 c1 = areaCentroid(moved->polygon);
  EXPECT_NEAR(c1.x - c0.x, 60 / m.scale, 1.5 / m.scale);
  EXPECT_NEAR(c1.y - c0.y, 40 / m.scale, 1.5 / m.scale);
  // turned 10° about its centroid: the first edge's direction changed by 10°
  auto angle = [](const Polygon& p) { return std::atan2(p.outer[1].y - p.outer[0].y, p.outer[1].x - p.outer[0].x); };
  EXPECT_NEAR(radToDeg(wrapPi(angle(moved->polygon) - angle(block->polygon))), 10.0, 1e-6);
  EXPECT_EQ(after.obstacles.size(), before.obstacles.size());
}

// The scene is the Session's (docs/studio.md "Editing"): a drag is a local preview until the mouse
// is released, then one Session command; a scripted command edits the Session's scene too; undo is
// the Session's and restores its scene.
TEST(StudioEditor, EditsGoThroughTheSessionAndUndoRestoresItsScene) {
  if (!haveXvfb()) GTEST_SKIP() << "xvfb-run is not installed";
  fs::path d = outDir();
  // where the table view puts things at this window size
  const nlohmann::json table = tableGeometry("session-probe");
  ASSERT_FALSE(table.is_null());
  ViewMap m(table);
  const Scene before = scene();
  const Obstacle* block = obstacleIn(before, "block-middle");
  ASSERT_TRUE(block);
  const Vec2 c0 = areaCentroid(block->polygon);
  const double gx = m.px(c0.x) + 6, gy = m.py(c0.y) + 15;
  fs::path mid = d / "session-mid-drag.png", dropped = d / "session-dropped.png", turned = d / "session-turned.png",
           undone = d / "session-undone.png";
  fs::path saved = d / "session-undone.json";
  fs::remove(saved);
  nlohmann::json script = grabAndDrag(gx, gy);
  for (const nlohmann::json& a : nlohmann::json::array({
      {{"action", "screenshot"}, {"file", mid.string()}},  // the mouse still down
      {{"action", "mouse"}, {"down", false}},
      {{"action", "screenshot"}, {"file", dropped.string()}},
      {{"action", "rotate_obstacle"}, {"id", "block-middle"}, {"deg", 30}},  // a Session command from the script
      {{"action", "screenshot"}, {"file", turned.string()}},
      {{"action", "undo"}},
      {{"action", "undo"}},
      {{"action", "screenshot"}, {"file", undone.string()}},
      {{"action", "save"}, {"file", saved.string()}},
  }))
    script.push_back(a);
  RunResult r = run(kScene + " --frames 1 --script " + writeScript("session-edits.json", script));
  ASSERT_EQ(r.code, 0) << r.out;
  auto centroid = [](const nlohmann::json& g) {
    const auto& c = g["session"]["obstacle_centroids"]["block-middle"];
    return Vec2{c[0].get<double>(), c[1].get<double>()};
  };
  const Vec2 moved{c0.x + 60 / m.scale, c0.y + 40 / m.scale};
  // mid-drag: the view draws the preview where the mouse is, the Session's scene has not changed
  const nlohmann::json gm = loadJson(mid.string() + ".json");
  EXPECT_NEAR(norm(centroid(gm) - c0), 0, 1e-9) << "the Session saw the drag before the release";
  EXPECT_EQ(gm["session"]["undo"], 0);
  EXPECT_GT(interiorMatch(loadPng(mid.string()), ViewMap(gm["table"]), translated(block->polygon, moved - c0),
                          roleColour(Role::SelectedObject), 6, nullptr), 0.6)
      << "the preview is not drawn where the drag is";
  // released: one Session edit
  const nlohmann::json gd = loadJson(dropped.string() + ".json");
  EXPECT_NEAR(centroid(gd).x, moved.x, 1.5 / m.scale);
  EXPECT_NEAR(centroid(gd).y, moved.y, 1.5 / m.scale);
  EXPECT_EQ(gd["session"]["undo"], 1);
  EXPECT_TRUE(gd["scene"]["dirty"].get<bool>());
  // the scripted rotate_obstacle went to the Session (its history grew)
  const nlohmann::json gt = loadJson(turned.string() + ".json");
  EXPECT_EQ(gt["session"]["undo"], 2);
  EXPECT_NEAR(norm(centroid(gt) - centroid(gd)), 0, 1e-9);  // turned about its centroid
  // two undos: the Session's scene is the file's again, vertex by vertex
  const nlohmann::json gu = loadJson(undone.string() + ".json");
  EXPECT_EQ(gu["session"]["undo"], 0);
  EXPECT_EQ(gu["session"]["redo"], 2);
  EXPECT_NEAR(norm(centroid(gu) - c0), 0, 1e-9);
  const Scene after = loadScene(saved.string());
  const Obstacle* back = obstacleIn(after, "block-middle");
  ASSERT_TRUE(back);
  ASSERT_EQ(back->polygon.outer.size(), block->polygon.outer.size());
  for (size_t i = 0; i < back->polygon.outer.size(); ++i)
    EXPECT_NEAR(norm(back->polygon.outer[i] - block->polygon.outer[i]), 0, 1e-9) << "vertex " << i;
  EXPECT_GT(interiorMatch(loadPng(undone.string()), ViewMap(gu["table"]), block->polygon, roleColour(Role::SelectedObject), 6,
                          nullptr),
            0.6)
      << "the view does not draw the restored block";
}
