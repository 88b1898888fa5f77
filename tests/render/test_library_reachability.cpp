// The library's tasks are solvable on their scene's grid: start and goal cells are free and joined by
// free cells through the 6-neighbourhood (θ wrapping). Here rather than in tests/scene because it
// needs the C-space builder (lcnp_render links lcnp_cspace).
#include "core/cspace/cspace.h"
#include "core/scene/scene_io.h"

#include <gtest/gtest.h>

#include <deque>
#include <map>

using namespace lcnp;

namespace {

bool connected(const OccupancyGrid& g, Cell a, Cell b) {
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

} // namespace

TEST(LibraryTasks, EveryTaskIsConnectedOnTheScenesGrid) {
  int checked = 0;
  for (const std::string& name : listEnvironments()) {
    Scene s = loadScene(resolveScenePath(name));
    GridSpec spec;
    spec.workspace = s.workspace;
    spec.nx = s.grid.nx;
    spec.ny = s.grid.ny;
    spec.nt = s.grid.nt;
    std::vector<Polygon> obstacles = obstaclePolygons(s.obstacles);
    std::map<std::string, OccupancyGrid> grids;  // one build per object
    for (const Task& t : s.tasks) {
      auto it = grids.find(t.object);
      if (it == grids.end()) it = grids.emplace(t.object, buildOccupancy(s.findObject(t.object)->polygon, obstacles, spec)).first;
      auto a = spec.cellOf(t.start), b = spec.cellOf(t.goal);
      ASSERT_TRUE(a && b) << name << "/" << t.id;
      EXPECT_FALSE(it->second.occupied(*a)) << name << "/" << t.id << ": start cell occupied";
      EXPECT_FALSE(it->second.occupied(*b)) << name << "/" << t.id << ": goal cell occupied";
      EXPECT_TRUE(connected(it->second, *a, *b)) << name << "/" << t.id << ": no free path on the grid";
      ++checked;
    }
  }
  EXPECT_GE(checked, 20);
}
