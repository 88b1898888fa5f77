// lcnp-studio's point robot (§1.2, Fig. 1-17, §1.2.3) under Xvfb: "point:fig1-4b" opens in the point
// view (the floor, the hole and the step in the obstacle colour, the nominal path); the run draws the
// traces of LCNP, the plain map and the behaviours in their colours; the scrubber shows LCNP's context
// at a step (its point and the walls the context marks); a pushing scene brings the pushing views back.
#include "core/point/point_domain.h"
#include "core/view/point_drawing.h"
#include "tests/ui/ui_util.h"

#include <gtest/gtest.h>

using namespace uitest;

namespace {

Rgba hexRgba(const std::string& h) {
  unsigned r = 0, g = 0, b = 0;
  std::sscanf(h.c_str() + 1, "%02x%02x%02x", &r, &g, &b);
  return {r / 255.0f, g / 255.0f, b / 255.0f, 1.0f};
}

// the best pixel of a (2r+1)² neighbourhood within tol of the colour
bool nearAround(const Image& im, double x, double y, Rgba c, int tol, int r = 2) {
  for (int dx = -r; dx <= r; ++dx)
    for (int dy = -r; dy <= r; ++dy)
      if (near(im.at(x + dx, y + dy), c, tol)) return true;
  return false;
}

} // namespace

TEST(StudioPoint, Fig1_4bRunDrawsTheThreeTracesAndLcnpsContext) {
  if (!haveXvfb()) GTEST_SKIP() << "xvfb-run is not installed";
  // The same runs as the studio's (point_run from seed 2, the thesis's errors, 60 actions), to pick
  // LCNP's first step whose context has a wall.
  PointRunOptions opt;
  opt.seed = 2;
  opt.method = PointMethod::Lcnp;
  const PointRun lcnp = runPoint(fig14bScene(), opt);
  int k = -1;
  for (size_t i = 0; i < lcnp.step_contexts.size() && k < 0; ++i)
    if (lcnp.step_contexts[i] > 0) k = int(i);
  ASSERT_GE(k, 0) << "LCNP's run meets no wall";
  fs::path d = outDir();
  nlohmann::json script = nlohmann::json::array({
      {{"action", "screenshot"}, {"file", (d / "point-open.png").string()}},
      {{"action", "point_run"}, {"seed", 2}},
      {{"action", "screenshot"}, {"file", (d / "point-run.png").string()}},
      {{"action", "point_scrub"}, {"step", k}},
      {{"action", "screenshot"}, {"file", (d / "point-scrub.png").string()}},
      {{"action", "load"}, {"file", "peg-in-hole"}},
      {{"action", "screenshot"}, {"file", (d / "point-then-push.png").string()}},
  });
  RunResult r = run("point:fig1-4b --frames 1 --script " + writeScript("point-run.json", script));
  ASSERT_EQ(r.code, 0) << r.out;

  // before the run: the point view alone, the obstacle drawn, no trace
  nlohmann::json g0 = loadJson((d / "point-open.png.json").string());
  EXPECT_EQ(g0["domain"], "point");
  EXPECT_TRUE(g0["point"]["view"]["visible"].get<bool>());
  EXPECT_FALSE(g0["table"]["visible"].get<bool>());
  EXPECT_EQ(g0["point"]["drawing"]["traces"].size(), 0u);
  ViewMap m(g0["point"]["view"]);
  EXPECT_GE(m.scale, 12.0) << "a lattice step is drawn tiny";
  Image open_im = loadPng((d / "point-open.png").string());
  ASSERT_GT(open_im.w, 0);
  Polygon outline;
  for (const auto& v : g0["point"]["drawing"]["outline"]) outline.outer.push_back({v[0].get<double>(), v[1].get<double>()});
  normalizeOrientation(outline);
  // the part of the obstacle inside the view: sample the step and the floor beside it
  const PointScene step = fig14bScene();
  int on = 0, n = 0;
  for (double x = step.step_x - 4; x <= step.step_x + step.step_width + 2; x += 0.5)
    for (double y = -1.2; y <= step.step_height - 0.2; y += 0.5) {
      if (!pointInPolygon(outline, {x, y}) || boundaryDistance(outline, {x, y}) < 0.2) continue;
      ++n;
      on += near(open_im.at(m.px(x), m.py(y)), roleColour(Role::Obstacle), 12);
    }
  EXPECT_GT(n, 20);
  EXPECT_GE(double(on) / n, 0.8) << "the floor and the step in the obstacle colour";
  // the nominal path's waypoints
  for (const auto& w : g0["point"]["drawing"]["nominal"])
    EXPECT_TRUE(nearAround(open_im, m.px(w[0]), m.py(w[1]), roleColour(Role::Path), 40)) << w.dump();

  // after the run: three traces, each ending in a dot of its colour
  nlohmann::json g1 = loadJson((d / "point-run.png.json").string());
  const nlohmann::json& traces = g1["point"]["drawing"]["traces"];
  ASSERT_EQ(traces.size(), 3u);
  EXPECT_EQ(traces[0]["method"], "lcnp");
  EXPECT_EQ(traces[0]["points"].size(), lcnp.trail.size()) << "the studio ran the same LCNP run";
  EXPECT_EQ(traces[2]["method"], "behaviours");
  EXPECT_TRUE(traces[2]["success"].get<bool>()) << "the behaviours climb Fig. 1-4b's step";
  Image run_im = loadPng((d / "point-run.png").string());
  const ViewMap m1(g1["point"]["view"]);  // the view fits the traces too
  int dots = 0;
  for (size_t i = 0; i < traces.size(); ++i) {
    const auto& last = traces[i]["points"].back();
    bool covered = false;  // a later trace ending at the same point draws its dot over this one
    for (size_t j = i + 1; j < traces.size(); ++j) covered = covered || traces[j]["points"].back() == last;
    if (covered) continue;
    ++dots;
    const double off = (double(i) - 1.0) * 0.12;
    EXPECT_TRUE(nearAround(run_im, m1.px(last[0].get<double>() + off), m1.py(last[1].get<double>() + off),
                           hexRgba(traces[i]["colour"]), 40, 1))
        << traces[i]["method"] << " ends without its dot";
  }
  EXPECT_GE(dots, 1);
  // each trace's own segments: the midpoint of its first move in its colour (traces start apart)
  for (size_t i = 0; i < traces.size(); ++i) {
    const auto& pts = traces[i]["points"];
    const double off = (double(i) - 1.0) * 0.12;
    for (size_t s = 0; s + 1 < pts.size(); ++s) {
      if (pts[s] == pts[s + 1]) continue;
      const double x = 0.5 * (pts[s][0].get<double>() + pts[s + 1][0].get<double>()) + off;
      const double y = 0.5 * (pts[s][1].get<double>() + pts[s + 1][1].get<double>()) + off;
      EXPECT_TRUE(nearAround(run_im, m1.px(x), m1.py(y), hexRgba(traces[i]["colour"]), 40, 2)) << traces[i]["method"] << " trace";
      break;
    }
  }
  EXPECT_EQ(g1["point"]["scrub"], g1["point"]["steps"]);

  // scrubbed to step k: LCNP's point boxed, each wall of the context it read boxed in red
  nlohmann::json g2 = loadJson((d / "point-scrub.png.json").string());
  EXPECT_EQ(g2["point"]["scrub"], k);
  Image scrub_im = loadPng((d / "point-scrub.png").string());
  const ViewMap m2(g2["point"]["view"]);
  const LatticePoint p = lcnp.trail[size_t(k)];
  const auto walls = contextWalls(lcnp.step_contexts[size_t(k)]);
  ASSERT_FALSE(walls.empty());
  for (const auto& w : walls) {
    // the wall box's edge away from the robot
    const double ex = w[0] ? p.x + w[0] * 1.5 : double(p.x), ey = w[1] ? p.y + w[1] * 1.5 : double(p.y);
    EXPECT_TRUE(nearAround(scrub_im, m2.px(ex), m2.py(ey), roleColour(Role::NeighbourOccupied), 40))
        << "wall (" << w[0] << ", " << w[1] << ") not boxed";
  }
  // the robot's own box: its edge on a side without a wall
  for (const auto& side : std::vector<std::array<int, 2>>{{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
    if (std::find(walls.begin(), walls.end(), side) != walls.end()) continue;
    EXPECT_TRUE(nearAround(scrub_im, m2.px(p.x + side[0] * 0.5), m2.py(p.y + side[1] * 0.5), roleColour(Role::CurrentCell), 40))
        << "the current point's box";
    break;
  }

  // a pushing scene turns the studio back
  nlohmann::json g3 = loadJson((d / "point-then-push.png.json").string());
  EXPECT_EQ(g3["domain"], "push");
  EXPECT_FALSE(g3["point"]["active"].get<bool>());
  EXPECT_TRUE(g3["table"]["visible"].get<bool>());
}
