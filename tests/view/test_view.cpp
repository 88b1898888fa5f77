// core/view: triangulation, scene drawing roles, slice bytes, context highlight, facet normals, JSON.
#include "core/view/cspace_view.h"
#include "core/view/scene_view.h"
#include "core/view/view_json.h"

#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>

using namespace lcnp;

namespace {

double trianglesArea(const std::vector<Triangle2>& ts) {
  double a = 0;
  for (const Triangle2& t : ts) a += 0.5 * cross(t[1] - t[0], t[2] - t[0]);
  return a;
}

Polygon rect(double x0, double y0, double x1, double y1) { return {{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, {}}; }

Scene oneBlockScene() {
  Scene s;
  s.name = "t";
  s.grid = {32, 32, 12};
  Obstacle o;
  o.id = "block";
  o.polygon = rect(0.2, 0.2, 0.3, 0.3);
  s.obstacles.push_back(o);
  Object obj;
  obj.id = "peg";
  obj.polygon = centredOnCentroid(rect(0, 0, 0.02, 0.06));
  s.objects.push_back(obj);
  Task t;
  t.id = "go";
  t.object = "peg";
  t.start = {0.05, 0.05, 0};
  t.goal = {0.4, 0.4, kPi / 2};
  s.tasks.push_back(t);
  return s;
}

} // namespace

TEST(Triangulate, ConvexAreaMatches) {
  Polygon p = rect(0, 0, 2, 1);
  auto ts = triangulate(p);
  EXPECT_EQ(ts.size(), 2u);
  EXPECT_NEAR(trianglesArea(ts), 2.0, 1e-12);
}

TEST(Triangulate, NonConvexLShapeAreaMatchesAndTrianglesAreCcw) {
  Polygon l{{{0, 0}, {3, 0}, {3, 1}, {1, 1}, {1, 3}, {0, 3}}, {}};
  auto ts = triangulate(l);
  EXPECT_EQ(ts.size(), 4u);
  EXPECT_NEAR(trianglesArea(ts), area(l), 1e-12);
  for (const auto& t : ts) EXPECT_GT(cross(t[1] - t[0], t[2] - t[0]), 0);
  // no triangle covers the notch
  for (const auto& t : ts) {
    Polygon tri{{t[0], t[1], t[2]}, {}};
    EXPECT_FALSE(pointInPolygon(tri, {2, 2}));
  }
}

TEST(Triangulate, ClockwiseInputIsFixedUp) {
  Polygon p{{{0, 0}, {0, 1}, {1, 1}, {1, 0}}, {}};
  EXPECT_NEAR(trianglesArea(triangulate(p)), 1.0, 1e-12);
}

TEST(Triangulate, HolesAreLeftOpen) {
  Polygon p = rect(0, 0, 4, 4);
  p.holes.push_back({{1, 1}, {1, 2}, {2, 2}, {2, 1}});
  p.holes.push_back({{2.5, 2.5}, {2.5, 3.5}, {3.5, 3.5}, {3.5, 2.5}});
  auto ts = triangulate(p);
  EXPECT_NEAR(trianglesArea(ts), 16.0 - 1.0 - 1.0, 1e-9);
  for (const auto& t : ts) {
    Vec2 c = (1.0 / 3.0) * (t[0] + t[1] + t[2]);
    EXPECT_TRUE(pointInPolygon(p, c)) << c.x << "," << c.y;
  }
}

TEST(Triangulate, DegenerateGivesNothing) {
  EXPECT_TRUE(triangulate(Polygon{{{0, 0}, {1, 1}}, {}}).empty());
}

TEST(SceneView, RolesOrderAndGhosts) {
  Scene s = oneBlockScene();
  SceneDrawing d = drawScene(s, {});
  ASSERT_EQ(d.shapes.size(), 3u);  // obstacle, goal ghost, object
  EXPECT_EQ(d.shapes[0].role, Role::Obstacle);
  EXPECT_EQ(d.shapes[1].role, Role::GoalGhost);
  EXPECT_EQ(d.shapes[2].role, Role::Object);
  Vec2 c = areaCentroid(d.shapes[2].polygon);
  EXPECT_NEAR(c.x, 0.05, 1e-12);
  EXPECT_NEAR(c.y, 0.05, 1e-12);
  // goal turned by 90°: the 2 × 6 cm peg lies along x
  Box2 gb = bounds(d.shapes[1].polygon);
  EXPECT_NEAR(gb.xmax - gb.xmin, 0.06, 1e-9);
  // inch grid: 17 interior lines each way on the 18 in table
  EXPECT_EQ(d.grid.size(), 34u);

  SceneViewOptions opt;
  opt.current = Pose2{0.1, 0.1, 0};
  opt.selected = "block";
  d = drawScene(s, opt);
  ASSERT_EQ(d.shapes.size(), 4u);
  EXPECT_EQ(d.shapes[0].role, Role::SelectedObject);
  EXPECT_EQ(d.shapes[2].role, Role::StartGhost);
  EXPECT_NEAR(areaCentroid(d.shapes[3].polygon).x, 0.1, 1e-12);
}

TEST(SceneView, PickPrefersObjectOnTop) {
  Scene s = oneBlockScene();
  s.tasks[0].start = {0.25, 0.25, 0};  // object over the block
  SceneDrawing d = drawScene(s, {});
  int k = pickShape(d, {0.25, 0.25});
  ASSERT_GE(k, 0);
  EXPECT_EQ(d.shapes[size_t(k)].role, Role::Object);
  k = pickShape(d, {0.29, 0.21});
  ASSERT_GE(k, 0);
  EXPECT_EQ(d.shapes[size_t(k)].role, Role::Obstacle);
  EXPECT_EQ(pickShape(d, {0.01, 0.44}), -1);
}

// A library scene holds many tasks; by default only the shown task's object is drawn, the others'
// objects at their starts only when asked for.
TEST(SceneView, OtherTasksObjectsAreDrawnOnlyWhenAskedFor) {
  Scene s = oneBlockScene();
  Object bar;
  bar.id = "bar";
  bar.polygon = centredOnCentroid(rect(0, 0, 0.01, 0.08));
  s.objects.push_back(bar);
  Task t2 = s.tasks[0];
  t2.id = "go-bar";
  t2.object = "bar";
  t2.start = {0.1, 0.35, 0};
  s.tasks.push_back(t2);
  auto ids = [](const SceneDrawing& d) {
    std::vector<std::string> out;
    for (const DrawShape& sh : d.shapes)
      if (sh.role == Role::Object) out.push_back(sh.id);
    return out;
  };
  EXPECT_EQ(ids(drawScene(s, {})), std::vector<std::string>{"peg"});
  SceneViewOptions o;
  o.task = 1;
  EXPECT_EQ(ids(drawScene(s, o)), std::vector<std::string>{"bar"});
  o.other_tasks = true;
  const std::vector<std::string> both = ids(drawScene(s, o));
  EXPECT_EQ(both.size(), 2u);
  EXPECT_NE(std::find(both.begin(), both.end(), "peg"), both.end());
}

TEST(SceneView, PathSegments) {
  auto l = drawPath({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}});
  ASSERT_EQ(l.size(), 2u);
  EXPECT_EQ(l[1].a.x, 1.0);
  EXPECT_EQ(l[1].b.y, 1.0);
}

TEST(CSpaceView, SliceBytesMatchGridAndBoundaryIsGiven) {
  Scene s = oneBlockScene();
  GridSpec spec{s.grid.nx, s.grid.ny, s.grid.nt, s.workspace};
  std::vector<Polygon> obs{s.obstacles[0].polygon};
  OccupancyGrid g = buildOccupancy(s.objects[0].polygon, obs, spec);
  SliceDrawing sl = drawSlice(g, 3 + spec.nt, s.objects[0].polygon, obs);
  EXPECT_EQ(sl.k, 3);
  EXPECT_NEAR(sl.theta, 3 * spec.dtheta(), 1e-12);
  ASSERT_EQ(sl.occupied.size(), size_t(spec.nx * spec.ny));
  size_t occ = 0;
  for (int j = 0; j < spec.ny; ++j)
    for (int i = 0; i < spec.nx; ++i) {
      EXPECT_EQ(sl.occupied[size_t(j * spec.nx + i)], g.occupied({i, j, 3}) ? 1 : 0);
      occ += sl.occupied[size_t(j * spec.nx + i)];
    }
  EXPECT_GT(occ, 0u);
  EXPECT_FALSE(sl.boundary.empty());
  auto rgba = sliceRgba(sl);
  ASSERT_EQ(rgba.size(), sl.occupied.size() * 4);
  // the block's middle is occupied → occupied colour; a corner far from everything is free
  size_t mid = size_t(std::lround((0.25 / 0.4572) * 32 - 0.5)) * 33;  // i = j
  EXPECT_EQ(sl.occupied[mid], 1);
  EXPECT_EQ(rgba[4 * mid], uint8_t(roleColour(Role::OccupiedCell).r * 255 + 0.5f));
}

TEST(CSpaceView, ContextHighlightMatchesGrid) {
  GridSpec spec{8, 8, 4, {0, 0, 1, 1}};
  OccupancyGrid g(spec);
  g.set({4, 3, 0}, true);   // +x of (3,3,0)
  g.set({3, 3, 3}, true);   // −θ (wraps)
  ContextHighlight h = contextHighlight(g, {3, 3, 0});
  EXPECT_EQ(h.bits, g.context({3, 3, 0}));
  EXPECT_EQ(h.bits, kPlusX | kMinusTheta);
  EXPECT_EQ(h.bit_string, "100001");
  EXPECT_EQ(h.neighbours[0].role, Role::NeighbourOccupied);
  EXPECT_EQ(h.neighbours[1].role, Role::NeighbourFree);
  EXPECT_EQ(h.neighbours[5].cell.k, 3);
  EXPECT_NEAR(h.current.rect.xmin, 3.0 / 8, 1e-12);
  EXPECT_NEAR(h.neighbours[0].rect.xmin, 4.0 / 8, 1e-12);
  // at the border the outside neighbour counts as occupied
  ContextHighlight e = contextHighlight(g, {0, 0, 1});
  EXPECT_FALSE(e.neighbours[1].in_grid);
  EXPECT_TRUE(e.neighbours[1].occupied);
}

TEST(CSpaceView, FacetNormalsAreUnitAndPerpendicular) {
  FacetMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 0}};
  m.triangles = {{0, 1, 2}, {0, 3, 1}, {0, 1, 9}};  // second degenerate, third out of range
  FacetDrawing d = drawFacets(m, {0, 0, 2, 2});
  ASSERT_EQ(d.triangleCount(), 1u);
  EXPECT_FLOAT_EQ(d.positions[1][0], 0.5f);
  EXPECT_FLOAT_EQ(d.normals[0][2], 1.0f);
  auto c = cubePoint({1, 0.5, -kPi / 2}, {0, 0, 2, 2});
  EXPECT_FLOAT_EQ(c[0], 0.5f);
  EXPECT_FLOAT_EQ(c[1], 0.25f);
  EXPECT_FLOAT_EQ(c[2], 0.75f);
}

TEST(ViewJson, SceneAndPalette) {
  nlohmann::json j = toJson(drawScene(oneBlockScene(), {}));
  ASSERT_EQ(j["shapes"].size(), 3u);
  EXPECT_EQ(j["shapes"][0]["role"], "obstacle");
  EXPECT_EQ(j["shapes"][0]["triangles"].size(), 2u);
  EXPECT_EQ(j["shapes"][1]["pose"]["theta_deg"].get<double>(), 90.0);
  EXPECT_EQ(paletteJson()["free-cell"], "#ffffffff");
  EXPECT_EQ(colourHex({1, 0, 0.5f, 1}), "#ff0080ff");
}
