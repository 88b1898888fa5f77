// The task library (issue #15): 30 shapes × 20 tasks, each labelled, and every task solvable on its
// scene's grid: start and goal free and joined by free cells through the 6-neighbourhood (θ
// wrapping). Here rather than in tests/scene because it needs the C-space builder (lcnp_render links
// lcnp_cspace). The connectivity check core/cspace/task_check.h is tested against a plain
// breadth-first search, then run on the library.
#include "core/cspace/cspace.h"
#include "core/cspace/task_check.h"
#include "core/scene/scene_io.h"

#include <gtest/gtest.h>

#include <deque>
#include <map>
#include <set>

using namespace lcnp;

namespace {

// The oracle: breadth-first search from a to b over free cells.
bool connectedBfs(const OccupancyGrid& g, Cell a, Cell b) {
  if (g.occupied(a) || g.occupied(b)) return false;
  std::vector<uint8_t> seen(g.spec.cellCount(), 0);
  std::deque<Cell> q{a};
  seen[g.spec.index(a)] = 1;
  while (!q.empty()) {
    Cell c = q.front();
    q.pop_front();
    if (c == b) return true;
    for (int d = 0; d < 6; ++d) {
      Cell n = g.spec.neighbour(c, d);
      if (!g.spec.inRange(n) || g.occupied(n)) continue;
      uint8_t& s = seen[g.spec.index(n)];
      if (!s) {
        s = 1;
        q.push_back(n);
      }
    }
  }
  return false;
}

Scene twoRooms(bool door) {
  Scene s;
  s.name = "rooms";
  s.grid = {32, 32, 12};
  Obstacle w;
  w.id = "divider";
  const double y0 = 0.22, y1 = 0.24;
  w.polygon.outer = door ? Loop{{0, y0}, {0.30, y0}, {0.30, y1}, {0, y1}} : Loop{{0, y0}, {0.4572, y0}, {0.4572, y1}, {0, y1}};
  s.obstacles.push_back(w);
  Object o;
  o.id = "sq";
  o.polygon.outer = {{-0.0127, -0.0127}, {0.0127, -0.0127}, {0.0127, 0.0127}, {-0.0127, 0.0127}};
  s.objects.push_back(o);
  Task t;
  t.id = "across";
  t.object = "sq";
  t.start = {0.1, 0.1, 0};
  t.goal = {0.1, 0.35, 0};
  t.label = "gap";
  s.tasks.push_back(t);
  t.id = "into-wall";
  t.goal = {0.1, 0.23, 0};
  s.tasks.push_back(t);
  return s;
}

} // namespace

TEST(TaskCheck, ComponentsAgreeWithBreadthFirstSearch) {
  for (bool door : {false, true}) {
    const Scene s = twoRooms(door);
    const GridSpec spec{s.grid.nx, s.grid.ny, s.grid.nt, s.workspace};
    const OccupancyGrid g = buildOccupancy(s.objects[0].polygon, obstaclePolygons(s.obstacles), spec);
    const FreeComponents fc = freeComponents(g);
    ASSERT_EQ(fc.id.size(), spec.cellCount());
    EXPECT_EQ(fc.count, door ? 1u : 2u) << "door " << door;
    // Every occupied cell has id 0, every free one an id; a few cell pairs checked against the BFS.
    for (size_t i = 0; i < g.occ.size(); ++i) EXPECT_EQ(fc.id[i] == 0, g.occ[i] != 0);
    const std::vector<Cell> probes = {{3, 3, 0}, {28, 3, 5}, {3, 28, 11}, {28, 28, 6}, {16, 10, 3}, {16, 20, 9}};
    for (Cell a : probes)
      for (Cell b : probes)
        if (!g.occupied(a) && !g.occupied(b))
          EXPECT_EQ(fc.id[spec.index(a)] == fc.id[spec.index(b)], connectedBfs(g, a, b));
  }
}

TEST(TaskCheck, SaysFreeConnectedOrWhy) {
  std::vector<TaskCheck> open = checkSceneTasks(twoRooms(true));
  ASSERT_EQ(open.size(), 2u);
  EXPECT_TRUE(open[0].ok());
  EXPECT_EQ(open[0].verdict(), "free, connected");
  EXPECT_EQ(open[0].label, "gap");
  EXPECT_FALSE(open[1].ok());  // the goal sits on the divider
  EXPECT_EQ(open[1].goal_hits, std::vector<std::string>{"divider"});
  EXPECT_NE(open[1].verdict().find("goal overlaps divider"), std::string::npos) << open[1].verdict();
  EXPECT_NE(open[1].verdict().find("goal cell occupied"), std::string::npos) << open[1].verdict();
  std::vector<TaskCheck> shut = checkSceneTasks(twoRooms(false));
  EXPECT_FALSE(shut[0].ok());
  EXPECT_TRUE(shut[0].start_cell_free && shut[0].goal_cell_free);
  EXPECT_EQ(shut[0].verdict(), "start and goal not connected by free cells");
}

TEST(LibraryTasks, ThirtyShapesTwentyLabelledFreeTasksEach) {
  std::map<std::string, int> per_shape;
  std::map<std::string, int> per_label;
  int total = 0;
  for (const std::string& name : listEnvironments()) {
    Scene s = loadScene(resolveScenePath(name));
    for (const Task& t : s.tasks) {
      const Object* o = s.findObject(t.object);
      ASSERT_NE(o, nullptr);
      EXPECT_FALSE(o->shape.empty()) << name << "/" << t.id << ": a library task's object is a library shape";
      EXPECT_TRUE(isTaskLabel(t.label)) << name << "/" << t.id << ": label \"" << t.label << "\"";
      EXPECT_TRUE(collidingObstacles(s, o->polygon, t.start).empty()) << name << "/" << t.id << ": start not free";
      EXPECT_TRUE(collidingObstacles(s, o->polygon, t.goal).empty()) << name << "/" << t.id << ": goal not free";
      ++per_shape[o->shape], ++per_label[t.label], ++total;
    }
  }
  EXPECT_EQ(per_shape.size(), 30u);
  for (const auto& [shape, n] : per_shape) EXPECT_EQ(n, 20) << shape;
  EXPECT_EQ(total, 600);
  for (const std::string& l : taskLabels()) EXPECT_GE(per_label[l], 10) << "label " << l << " is used";
}

// Every task of a deterministic sample — in each scene the first 4 tasks of each label (the
// hand-placed ones come first) — is free and connected on its scene's grid. The whole library (600
// tasks, one C-space per scene and object) is checked by `lcnp tasks --all --check`, which the
// generator runs before writing; here a sample keeps the suite's time down.
TEST(LibraryTasks, SampleIsFreeAndConnectedOnTheScenesGrid) {
  int checked = 0;
  for (const std::string& name : listEnvironments()) {
    Scene s = loadScene(resolveScenePath(name));
    std::map<std::string, int> taken;
    std::vector<Task> sample;
    for (const Task& t : s.tasks)
      if (taken[t.label]++ < 4) sample.push_back(t);
    s.tasks = sample;
    for (const TaskCheck& c : checkSceneTasks(s)) {
      EXPECT_TRUE(c.ok()) << name << "/" << c.task << ": " << c.verdict();
      ++checked;
    }
  }
  EXPECT_GE(checked, 30);
}
