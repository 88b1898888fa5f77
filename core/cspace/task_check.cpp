#include "core/cspace/task_check.h"

#include "core/cspace/cspace.h"
#include "core/scene/scene_io.h"
#include "core/util/error.h"

#include <chrono>
#include <map>

namespace lcnp {

FreeComponents freeComponents(const OccupancyGrid& g) {
  const GridSpec& s = g.spec;
  FreeComponents out;
  out.id.assign(s.cellCount(), 0);
  std::vector<size_t> stack;
  for (size_t start = 0; start < out.id.size(); ++start) {
    if (g.occ[start] || out.id[start]) continue;
    const uint32_t id = ++out.count;
    out.id[start] = id;
    stack.assign(1, start);
    while (!stack.empty()) {
      const Cell c = s.cellOfIndex(stack.back());
      stack.pop_back();
      for (int d = 0; d < 6; ++d) {
        const Cell n = s.neighbour(c, d);
        if (!s.inRange(n)) continue;
        const size_t ni = s.index(n);
        if (g.occ[ni] || out.id[ni]) continue;
        out.id[ni] = id;
        stack.push_back(ni);
      }
    }
  }
  return out;
}

std::string TaskCheck::verdict() const {
  if (ok()) return "free, connected";
  std::string r;
  auto add = [&](const std::string& s) { r += (r.empty() ? "" : "; ") + s; };
  auto hits = [&](const char* which, const std::vector<std::string>& h) {
    if (h.empty()) return;
    std::string l;
    for (const std::string& x : h) l += (l.empty() ? "" : ", ") + x;
    add(std::string(which) + " overlaps " + l);
  };
  hits("start", start_hits);
  hits("goal", goal_hits);
  if (!start_cell_free) add("start cell occupied on the grid");
  if (!goal_cell_free) add("goal cell occupied on the grid");
  if (start_cell_free && goal_cell_free && !connected) add("start and goal not connected by free cells");
  return r;
}

std::vector<TaskCheck> checkSceneTasks(const Scene& scene, const std::function<void(int, int)>& progress,
                                       const CancelToken& cancel) {
  const GridSpec spec{scene.grid.nx, scene.grid.ny, scene.grid.nt, scene.workspace};
  const std::vector<Polygon> obstacles = obstaclePolygons(scene.obstacles);
  struct Built {
    OccupancyGrid grid;
    FreeComponents comps;
  };
  std::map<std::string, Built> by_object;
  std::vector<TaskCheck> out;
  int done = 0;
  for (const Task& t : scene.tasks) {
    if (cancel.cancelled()) throw Cancelled();
    const auto t0 = std::chrono::steady_clock::now();
    const Object* o = scene.findObject(t.object);
    TaskCheck c;
    c.task = t.id;
    c.object = t.object;
    c.label = t.label;
    if (!o) throw InputError(scene.source_file, "/tasks", "task '" + t.id + "' names unknown object '" + t.object + "'");
    c.start_hits = collidingObstacles(scene, o->polygon, t.start);
    c.goal_hits = collidingObstacles(scene, o->polygon, t.goal);
    auto it = by_object.find(o->id);
    if (it == by_object.end()) {
      Built b;
      b.grid = buildOccupancy(o->polygon, obstacles, spec, {}, cancel);
      b.comps = freeComponents(b.grid);
      it = by_object.emplace(o->id, std::move(b)).first;
    }
    const Built& b = it->second;
    const auto a = spec.cellOf(t.start), g = spec.cellOf(t.goal);
    c.start_cell_free = a && !b.grid.occupied(*a);
    c.goal_cell_free = g && !b.grid.occupied(*g);
    c.connected = c.start_cell_free && c.goal_cell_free && b.comps.id[spec.index(*a)] == b.comps.id[spec.index(*g)];
    c.check_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    out.push_back(c);
    if (progress) progress(++done, int(scene.tasks.size()));
  }
  return out;
}

} // namespace lcnp
