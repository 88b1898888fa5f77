// What a person reads in lcnp-studio at 1280×800 (issue 17): legends with every entry inside their
// view in the tiled layout, the run overlay's legend, table labels that name the pushed object and
// never overlap, a scale bar that follows the zoom, tab names that fit, Esc closing the Open dialog,
// and the context panel showing the run's last cell after the run ended. Each test drives the real
// program with a --script and reads the screenshot's geometry sidecar (and its pixels).
#include "core/cspace/cspace.h"
#include "core/scene/scene_io.h"
#include "tests/ui/ui_util.h"

#include <gtest/gtest.h>

using namespace uitest;
using namespace lcnp;

namespace {

bool overlap(const nlohmann::json& a, const nlohmann::json& b) {
  return a[0].get<double>() < b[2].get<double>() && b[0].get<double>() < a[2].get<double>() &&
         a[1].get<double>() < b[3].get<double>() && b[1].get<double>() < a[3].get<double>();
}

std::vector<std::string> legendRoles(const nlohmann::json& legend) {
  std::vector<std::string> out;
  for (const auto& e : legend["entries"]) out.push_back(e["role"]);
  return out;
}

bool has(const std::vector<std::string>& v, const std::string& x) { return std::find(v.begin(), v.end(), x) != v.end(); }

} // namespace

TEST(StudioReadable, TiledLegendsShowEveryEntryAndTheRunOverlayInsideTheirViews) {
  if (!haveXvfb()) GTEST_SKIP() << "xvfb-run is not installed";
  fs::path d = outDir();
  nlohmann::json script = nlohmann::json::array({
      {{"action", "wait_cspace"}},
      {{"action", "plan"}},
      {{"action", "step"}, {"n", 4}},
      {{"action", "select_view"}, {"view", "tiled"}},
      {{"action", "screenshot"}, {"file", (d / "readable-tiled.png").string()}},
  });
  RunResult r = run(kScene + " --frames 1 --script " + writeScript("readable-tiled.json", script));
  ASSERT_EQ(r.code, 0) << r.out;
  nlohmann::json g = loadJson((d / "readable-tiled.png.json").string());
  ASSERT_TRUE(g["legends"].contains("table") && g["legends"].contains("slice") && g["legends"].contains("facets")) << g["legends"];
  for (const char* view : {"table", "slice", "facets"}) {
    const auto& l = g["legends"][view];
    EXPECT_TRUE(l["inside"].get<bool>()) << view << ": an entry runs past the view's edge " << l.dump();
    for (const auto& e : l["entries"]) {
      EXPECT_LE(e["right"].get<double>(), l["origin"][0].get<double>() + l["width"].get<double>()) << view << " " << e;
      const std::string role = e["role"];
      if (role.find('-') != std::string::npos) EXPECT_NE(e["label"], role) << "a code name, not a label";
    }
  }
  // the table's legend names the scene's things and, with a run, its overlay
  const std::vector<std::string> t = legendRoles(g["legends"]["table"]);
  for (const char* role : {"obstacle", "object", "start-ghost", "goal-ghost", "path", "trail", "sensed-pose", "push", "target"})
    EXPECT_TRUE(has(t, role)) << "the table legend lacks " << role;
  EXPECT_EQ(legendRoles(g["legends"]["slice"]).size(), 7u);
  EXPECT_EQ(legendRoles(g["legends"]["facets"]).size(), 7u);
  EXPECT_GE(g["legends"]["table"]["rows"].get<int>(), 2) << "the tiled table view is narrow: its legend wraps";
  // the pixels: legend text (light grey) in the last row of each view's legend strip
  Image im = loadPng((d / "readable-tiled.png").string());
  const auto& tl = g["legends"]["table"];
  const auto& last = tl["entries"].back();
  int light = 0;
  for (int y = int(last["y"]); y < int(last["y"]) + 14; ++y)
    for (int x = int(last["x"]) + 16; x < int(last["right"]); ++x)
      if (x >= 0 && y >= 0 && x < im.w && y < im.h) light += im.at(x, y)[0] > 170 && im.at(x, y)[1] > 170;
  EXPECT_GT(light, 10) << "the last table legend entry is drawn";
  EXPECT_TRUE(g["tabs_fit"].get<bool>()) << "the side panel's tab names are cut at 1280×800";
  EXPECT_FALSE(g.contains("pose_warning")) << "the library task's goal (the peg in its hole) is free: " << g["pose_warning"];
}

TEST(StudioReadable, TableLabelsNameThePushedObjectAndDoNotOverlap) {
  if (!haveXvfb()) GTEST_SKIP() << "xvfb-run is not installed";
  fs::path d = outDir();
  // the goal moved next to the object's start: their labels would collide ("gpeg")
  Scene s = loadScene(kScene);
  const Task& t = s.tasks[0];
  nlohmann::json script = nlohmann::json::array({
      {{"action", "move"}, {"id", t.object}, {"x", t.start.x + 0.01}, {"y", t.start.y + 0.005}, {"goal", true}},
      {{"action", "select_view"}, {"view", "table"}},
      {{"action", "screenshot"}, {"file", (d / "readable-labels.png").string()}},
  });
  RunResult r = run(kScene + " --frames 1 --script " + writeScript("readable-labels.json", script));
  ASSERT_EQ(r.code, 0) << r.out;
  nlohmann::json g = loadJson((d / "readable-labels.png.json").string());
  const auto& labels = g["labels"];
  ASSERT_TRUE(labels.is_array() && labels.size() >= 2) << g.dump();
  bool pushed = false, goal = false;
  for (const auto& l : labels) {
    pushed = pushed || l["text"] == "pushed: " + t.object;
    goal = goal || l["text"] == "goal";
  }
  EXPECT_TRUE(pushed && goal) << labels;
  for (size_t i = 0; i < labels.size(); ++i)
    for (size_t j = i + 1; j < labels.size(); ++j)
      EXPECT_FALSE(overlap(labels[i]["rect"], labels[j]["rect"])) << labels[i] << " overlaps " << labels[j];
}

TEST(StudioReadable, ScaleBarFollowsTheZoomAndTheTableFitsItsView) {
  if (!haveXvfb()) GTEST_SKIP() << "xvfb-run is not installed";
  fs::path d = outDir();
  nlohmann::json script = nlohmann::json::array({
      {{"action", "select_view"}, {"view", "tiled"}},
      {{"action", "screenshot"}, {"file", (d / "readable-fit-tiled.png").string()}},
      {{"action", "select_view"}, {"view", "table"}},
      {{"action", "screenshot"}, {"file", (d / "readable-fit-table.png").string()}},
      {{"action", "zoom"}, {"view", "table"}, {"centre", nlohmann::json::array({0.2, 0.2})}, {"scale", 8000}},
      {{"action", "screenshot"}, {"file", (d / "readable-zoomed.png").string()}},
  });
  RunResult r = run(kScene + " --frames 1 --script " + writeScript("readable-zoom.json", script));
  ASSERT_EQ(r.code, 0) << r.out;
  Scene s = loadScene(kScene);
  const double ww = s.workspace.xmax - s.workspace.xmin, wh = s.workspace.ymax - s.workspace.ymin;
  for (const char* shot : {"readable-fit-tiled", "readable-fit-table"}) {
    nlohmann::json g = loadJson((d / (std::string(shot) + ".png.json")).string());
    const double scale = g["table"]["scale"], vw = g["table"]["size"][0], vh = g["table"]["size"][1];
    // the whole table in the view, filling most of its smaller side (fitted to this layout's size)
    EXPECT_LE(ww * scale, vw + 1) << shot;
    EXPECT_LE(wh * scale, vh + 1) << shot;
    EXPECT_GT(std::max(ww * scale / vw, wh * scale / vh), 0.85) << shot << ": the table is not fitted to its view";
    const double px = g["scale_bar"]["px"];
    EXPECT_GE(px, 40) << shot;
    EXPECT_LE(px, 160) << shot;
  }
  nlohmann::json fit = loadJson((d / "readable-fit-table.png.json").string());
  nlohmann::json zoom = loadJson((d / "readable-zoomed.png.json").string());
  EXPECT_LT(zoom["scale_bar"]["metres"].get<double>(), fit["scale_bar"]["metres"].get<double>())
      << "zoomed in, the bar stands for less: " << zoom["scale_bar"] << " vs " << fit["scale_bar"];
  EXPECT_GE(zoom["scale_bar"]["px"].get<double>(), 40);
  EXPECT_LE(zoom["scale_bar"]["px"].get<double>(), 160);
}

TEST(StudioReadable, EscClosesTheOpenDialog) {
  if (!haveXvfb()) GTEST_SKIP() << "xvfb-run is not installed";
  fs::path d = outDir();
  nlohmann::json script = nlohmann::json::array({
      {{"action", "key"}, {"key", "o"}, {"ctrl", true}},
      {{"action", "screenshot"}, {"file", (d / "readable-open.png").string()}},
      {{"action", "key"}, {"key", "escape"}},
      {{"action", "screenshot"}, {"file", (d / "readable-open-esc.png").string()}},
  });
  RunResult r = run(kScene + " --frames 1 --script " + writeScript("readable-esc.json", script));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(loadJson((d / "readable-open.png.json").string())["modal"], "Open scene");
  EXPECT_EQ(loadJson((d / "readable-open-esc.png.json").string())["modal"], "");
}

TEST(StudioReadable, AfterARunTheContextShowsItsLastCell) {
  if (!haveXvfb()) GTEST_SKIP() << "xvfb-run is not installed";
  fs::path d = outDir();
  nlohmann::json script = nlohmann::json::array({
      {{"action", "wait_cspace"}},
      {{"action", "plan"}},
      {{"action", "run"}, {"timeout_s", 60}},
      {{"action", "wait_idle"}},
      {{"action", "screenshot"}, {"file", (d / "readable-after-run.png").string()}},
  });
  RunResult r = run(kScene + " --frames 1 --script " + writeScript("readable-after.json", script));
  ASSERT_EQ(r.code, 0) << r.out;
  nlohmann::json g = loadJson((d / "readable-after-run.png.json").string());
  ASSERT_TRUE(g.contains("run") && g.contains("context_cell")) << g.dump();
  Scene s = loadScene(kScene);
  GridSpec spec{s.grid.nx, s.grid.ny, s.grid.nt, s.workspace};
  const Cell start = *spec.cellOf(s.tasks[0].start);
  const auto& c = g["context_cell"];
  EXPECT_FALSE(c[0] == start.i && c[1] == start.j && c[2] == start.k) << "the context shows the start cell after the run";
  const auto& p = g["run"].contains("true") ? g["run"]["true"] : g["run"]["sensed"];
  const Cell last = *spec.cellOf({p[0].get<double>(), p[1].get<double>(), p[2].get<double>()});
  EXPECT_EQ(c, nlohmann::json({last.i, last.j, last.k})) << "the context shows the run's last cell";
}

TEST(StudioReadable, AGoalInsideAnObstacleIsReportedWithItsSnapAndTheRunRefused) {
  if (!haveXvfb()) GTEST_SKIP() << "xvfb-run is not installed";
  fs::path d = outDir();
  Scene s = loadScene(kScene);
  const Task& t = s.tasks[0];
  const Obstacle* middle = nullptr;
  for (const Obstacle& o : s.obstacles)
    if (o.id == "block-middle") middle = &o;
  ASSERT_TRUE(middle);
  const Vec2 inside = areaCentroid(middle->polygon);
  nlohmann::json script = nlohmann::json::array({
      {{"action", "wait_cspace"}},
      {{"action", "move"}, {"id", t.object}, {"x", inside.x}, {"y", inside.y}, {"goal", true}},
      {{"action", "select_view"}, {"view", "table"}},
      {{"action", "plan"}},
      {{"action", "step"}},
      {{"action", "screenshot"}, {"file", (d / "readable-blocked.png").string()}},
      {{"action", "accept_snap"}},
      {{"action", "plan"}},
      {{"action", "screenshot"}, {"file", (d / "readable-snapped.png").string()}},
  });
  RunResult r = run(kScene + " --frames 1 --script " + writeScript("readable-blocked.json", script));
  ASSERT_EQ(r.code, 0) << r.out;
  nlohmann::json g = loadJson((d / "readable-blocked.png.json").string());
  ASSERT_TRUE(g.contains("pose_warning")) << "no warning for a goal inside block-middle";
  EXPECT_EQ(g["pose_warning"]["which"], "goal");
  ASSERT_TRUE(g["pose_warning"].contains("snapped"));
  const auto& sp = g["pose_warning"]["snapped"];
  EXPECT_FALSE(pointInPolygon(middle->polygon, {sp[0].get<double>(), sp[1].get<double>()})) << "the snapped goal is free";
  const std::string st = g["status_text"];
  EXPECT_NE(st.find("refused"), std::string::npos) << st;
  EXPECT_NE(st.find("not free"), std::string::npos) << st;
  EXPECT_FALSE(g.contains("run")) << "the step ran although the goal is not free";
  // the blocked pose drawn in red on the table
  Image im = loadPng((d / "readable-blocked.png").string());
  ViewMap m(g["table"]);
  int red = 0;
  const Box2 b = bounds(middle->polygon);
  for (int y = int(m.py(b.ymax)) - 10; y <= int(m.py(b.ymin)) + 10; ++y)
    for (int x = int(m.px(b.xmin)) - 10; x <= int(m.px(b.xmax)) + 10; ++x)
      if (x >= 0 && y >= 0 && x < im.w && y < im.h) red += near(im.at(x, y), Rgba{230 / 255.f, 40 / 255.f, 30 / 255.f, 1}, 30);
  EXPECT_GT(red, 30) << "the goal that is not free is outlined in red";
  // accepted: the goal is where the planner put it, and planning goes ahead
  nlohmann::json g2 = loadJson((d / "readable-snapped.png.json").string());
  EXPECT_FALSE(g2.contains("pose_warning"));
  EXPECT_EQ(g2["status_text"].get<std::string>().find("refused"), std::string::npos) << g2["status_text"];
}

TEST(StudioReadable, AnEditAfterARunKeepsItsLogForReplay) {
  if (!haveXvfb()) GTEST_SKIP() << "xvfb-run is not installed";
  fs::path d = outDir();
  nlohmann::json script = nlohmann::json::array({
      {{"action", "wait_cspace"}},
      {{"action", "plan"}},
      {{"action", "step"}, {"n", 5}},
      {{"action", "move"}, {"id", "block-middle"}, {"x", 0.32}, {"y", 0.2}},
      {{"action", "screenshot"}, {"file", (d / "readable-edit-kept.png").string()}},
  });
  RunResult r = run(kScene + " --frames 1 --script " + writeScript("readable-edit.json", script));
  ASSERT_EQ(r.code, 0) << r.out;
  nlohmann::json g = loadJson((d / "readable-edit-kept.png.json").string());
  EXPECT_GE(g["last_run_records"].get<int>(), 5) << "the edit dropped the run and its log";
}

// No text cut at a panel's edge at 1280×800: every panel tab (with a long rig error in Backend), each
// layout (the 3-D view's axis labels, the camera's labels). The studio's sidecar lists each glyph run
// drawn past its clip rectangle (ui/clipped_text.cpp); every screenshot's list must be empty.
TEST(StudioReadable, NoTextIsClippedAtAPanelEdge) {
  if (!haveXvfb()) GTEST_SKIP() << "xvfb-run is not installed";
  fs::path d = outDir();
  nlohmann::json script = nlohmann::json::array({{{"action", "wait_cspace"}}, {{"action", "plan"}}, {{"action", "step"}, {"n", 4}}});
  std::vector<std::string> shots;
  auto shot = [&](const std::string& name) {
    shots.push_back(name);
    script.push_back({{"action", "screenshot"}, {"file", (d / ("clip-" + name + ".png")).string()}});
  };
  for (const char* tab : {"scene", "run", "params", "backend"}) {
    script.push_back({{"action", "panel"}, {"tab", tab}});
    shot(std::string("tab-") + tab);
  }
  script.push_back({{"action", "backend"}, {"name", "rig"}, {"address", "nonsense-rig-address-without-a-port"}});
  script.push_back({{"action", "panel"}, {"tab", "backend"}});
  shot("backend-error");
  script.push_back({{"action", "backend"}, {"name", "sim"}});
  script.push_back({{"action", "panel"}, {"tab", "scene"}});
  for (const char* view : {"tiled", "table", "slice", "facets", "free", "hardware"}) {
    script.push_back({{"action", "select_view"}, {"view", view}});
    shot(std::string("view-") + view);
  }
  RunResult r = run(kScene + " --frames 1 --script " + writeScript("readable-clip.json", script));
  ASSERT_EQ(r.code, 0) << r.out;
  for (const std::string& s : shots) {
    nlohmann::json g = loadJson((d / ("clip-" + s + ".png.json")).string());
    ASSERT_TRUE(g.contains("clipped_text")) << s;
    EXPECT_TRUE(g["clipped_text"].empty()) << s << ": text cut at its panel's edge: " << g["clipped_text"].dump();
  }
  nlohmann::json g = loadJson((d / "clip-backend-error.png.json").string());
  EXPECT_FALSE(g["backend"]["error"].get<std::string>().empty()) << "the bad rig address is reported: " << g["backend"];
}
