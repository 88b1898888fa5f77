// The shape library and the environment library under assets/: sizes, kinds, validity of every task.
#include "core/scene/scene_io.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>

using namespace lcnp;

namespace {
constexpr double kInch = 0.0254;

bool hasTag(const std::string& id, const std::string& tag) {
  auto t = shapeTags(id);
  return std::find(t.begin(), t.end(), tag) != t.end();
}

// Is the loop convex (all turns one way)?
bool convex(const Loop& l) {
  for (size_t i = 0; i < l.size(); ++i) {
    Vec2 a = l[i], b = l[(i + 1) % l.size()], c = l[(i + 2) % l.size()];
    if (cross(b - a, c - b) < -1e-15) return false;  // outer loops are CCW after loading
  }
  return true;
}
} // namespace

TEST(ShapeLibrary, HasThirtyShapesSizedOneToSixInches) {
  std::vector<std::string> ids = listShapes();
  EXPECT_GE(ids.size(), 30u);
  for (const std::string& id : ids) {
    Polygon p = loadShape(id);
    Vec2 c = areaCentroid(p);
    EXPECT_NEAR(c.x, 0, 1e-9) << id;
    EXPECT_NEAR(c.y, 0, 1e-9) << id;
    EXPECT_GT(signedArea(p.outer), 0) << id;
    Box2 b = bounds(p);
    double size = std::max(b.xmax - b.xmin, b.ymax - b.ymin);
    EXPECT_GE(size, 1 * kInch - 1e-9) << id;
    EXPECT_LE(size, 6 * kInch + 1e-9) << id;
  }
}

TEST(ShapeLibrary, HasTheRequiredKinds) {
  std::vector<std::string> ids = listShapes();
  std::set<std::string> have(ids.begin(), ids.end());
  for (const char* id : {"l-shape", "rect-1x6", "rect-1x3"}) EXPECT_TRUE(have.count(id)) << id;
  std::map<std::string, int> kinds;
  int nonConvex = 0;
  for (const std::string& id : ids) {
    for (const std::string& t : shapeTags(id)) kinds[t]++;
    Polygon p = loadShape(id);
    if (!p.holes.empty() || !convex(p.outer)) ++nonConvex;
    // The tag agrees with the geometry.
    EXPECT_EQ(hasTag(id, "non-convex"), !p.holes.empty() || !convex(p.outer)) << id;
    EXPECT_EQ(hasTag(id, "hole"), !p.holes.empty()) << id;
  }
  for (const char* k : {"l-shape", "triangle", "square", "rectangle", "quadrilateral", "t-shape", "u-shape", "star", "hole"})
    EXPECT_GE(kinds[k], 1) << k;
  EXPECT_GE(kinds["l-shape"], 2);
  EXPECT_GE(kinds["triangle"], 2);
  EXPECT_GE(nonConvex, 5);
}

TEST(ShapeLibrary, TheBarIsOneBySixInches) {
  Polygon bar = loadShape("rect-1x6");
  Box2 b = bounds(bar);
  EXPECT_NEAR(b.xmax - b.xmin, 6 * kInch, 1e-9);
  EXPECT_NEAR(b.ymax - b.ymin, 1 * kInch, 1e-9);
  EXPECT_NEAR(area(bar), 6 * kInch * kInch, 1e-12);
  Polygon peg = loadShape("rect-1x3");
  EXPECT_NEAR(area(peg), 3 * kInch * kInch, 1e-12);
}

TEST(ShapeLibrary, UnknownShapeIsAnInputError) {
  EXPECT_THROW(loadShape("no-such-shape"), InputError);
  EXPECT_THROW(loadShape("../environments/gap"), InputError);
}

TEST(EnvironmentLibrary, HasTheRequiredEnvironments) {
  std::vector<std::string> names = listEnvironments();
  std::set<std::string> have(names.begin(), names.end());
  for (const char* n : {"open-table", "wall-slide", "gap", "peg-in-hole", "wall-sequence", "clutter"})
    EXPECT_TRUE(have.count(n)) << n;
  Scene clutter = loadScene(resolveScenePath("clutter"));
  EXPECT_GE(clutter.obstacles.size(), 14u);  // ten obstacles and four border walls
}

TEST(EnvironmentLibrary, EveryEnvironmentLoadsSavesAndReloadsEqual) {
  for (const std::string& name : listEnvironments()) {
    Scene a = loadScene(resolveScenePath(name));
    EXPECT_TRUE(a.warnings.empty()) << name;
    EXPECT_NEAR(a.workspace.xmax - a.workspace.xmin, 18 * kInch, 1e-9) << name;
    std::string tmp = (std::filesystem::temp_directory_path() / ("lcnp-env-" + name + ".json")).string();
    saveScene(a, tmp);
    Scene b = loadScene(tmp);
    std::filesystem::remove(tmp);
    EXPECT_EQ(sceneToJson(a).dump(), sceneToJson(b).dump()) << name;
    ASSERT_EQ(a.obstacles.size(), b.obstacles.size());
    for (size_t i = 0; i < a.obstacles.size(); ++i) {
      ASSERT_EQ(a.obstacles[i].polygon.outer.size(), b.obstacles[i].polygon.outer.size());
      for (size_t v = 0; v < a.obstacles[i].polygon.outer.size(); ++v) {
        EXPECT_NEAR(a.obstacles[i].polygon.outer[v].x, b.obstacles[i].polygon.outer[v].x, 1e-12);
        EXPECT_NEAR(a.obstacles[i].polygon.outer[v].y, b.obstacles[i].polygon.outer[v].y, 1e-12);
      }
    }
    ASSERT_EQ(a.tasks.size(), b.tasks.size());
    for (size_t t = 0; t < a.tasks.size(); ++t) {
      EXPECT_NEAR(a.tasks[t].start.theta, b.tasks[t].start.theta, 1e-12);
      EXPECT_NEAR(a.tasks[t].goal.x, b.tasks[t].goal.x, 1e-12);
    }
  }
}

TEST(EnvironmentLibrary, EveryTaskStartsAndEndsFreeInsideTheWorkspace) {
  int tasks = 0, lTasks = 0;
  std::set<std::string> lEnvironments;
  for (const std::string& name : listEnvironments()) {
    Scene s = loadScene(resolveScenePath(name));
    EXPECT_FALSE(s.tasks.empty()) << name;
    Polygon table;
    table.outer = {{s.workspace.xmin, s.workspace.ymin}, {s.workspace.xmax, s.workspace.ymin},
                   {s.workspace.xmax, s.workspace.ymax}, {s.workspace.xmin, s.workspace.ymax}};
    for (const Task& t : s.tasks) {
      ++tasks;
      const Object* o = s.findObject(t.object);
      ASSERT_NE(o, nullptr);
      if (o->shape == "l-shape") {
        ++lTasks;
        lEnvironments.insert(name);
      }
      for (const Pose2& pose : {t.start, t.goal}) {
        Polygon placed = transformed(o->polygon, pose);
        for (Vec2 v : placed.outer) EXPECT_TRUE(s.workspace.contains(v)) << name << "/" << t.id;
        for (const Obstacle& ob : s.obstacles)
          EXPECT_FALSE(polygonsOverlap(placed, ob.polygon)) << name << "/" << t.id << " hits " << ob.id;
        EXPECT_TRUE(collidingObstacles(s, o->polygon, pose).empty()) << name << "/" << t.id;
        // Not trivially close: grown by 5 mm (> one 128-cell) the object still touches nothing.
        Polygon grown = placed;
        Vec2 c{pose.x, pose.y};
        for (Vec2& v : grown.outer) v = c + (1.0 + 0.005 / norm(v - c)) * (v - c);
        for (const Obstacle& ob : s.obstacles)
          EXPECT_FALSE(polygonsOverlap(grown, ob.polygon)) << name << "/" << t.id << " too close to " << ob.id;
      }
      EXPECT_TRUE(polygonsOverlap(transformed(o->polygon, t.start), table));
    }
  }
  EXPECT_GE(tasks, 20);
  EXPECT_GE(lTasks, 5);
  EXPECT_GE(lEnvironments.size(), 4u);
}

TEST(EnvironmentLibrary, PegInHoleIsTheDefaultWithASlotALittleWiderThanThePeg) {
  Scene s = loadScene(resolveScenePath("peg-in-hole"));
  ASSERT_FALSE(s.tasks.empty());
  const Object* peg = s.findObject(s.tasks[0].object);
  ASSERT_NE(peg, nullptr);
  EXPECT_EQ(peg->shape, "rect-1x3");
  // At the goal the peg stands in the slot: moving it 7 mm sideways hits a block, 5 mm does not.
  Pose2 g = s.tasks[0].goal;
  for (double d : {-0.005, 0.005}) EXPECT_TRUE(collidingObstacles(s, peg->polygon, {g.x + d, g.y, g.theta}).empty());
  for (double d : {-0.007, 0.007}) EXPECT_FALSE(collidingObstacles(s, peg->polygon, {g.x + d, g.y, g.theta}).empty());
}
