#include "core/view/scene_view.h"

#include <cmath>

namespace lcnp {
namespace {

DrawShape shapeOf(std::string id, Role role, Polygon poly) {
  DrawShape s;
  s.id = std::move(id);
  s.role = role;
  s.polygon = std::move(poly);
  s.triangles = triangulate(s.polygon);
  return s;
}

void addTask(const Scene& scene, int t, const SceneViewOptions& opt, bool main, SceneDrawing& d,
             std::vector<DrawShape>& solids) {
  const Task& task = scene.tasks[size_t(t)];
  const Object* obj = scene.findObject(task.object);
  if (!obj) return;
  auto place = [&](Role role, const Pose2& pose) {
    DrawShape s = shapeOf(obj->id, role, transformed(obj->polygon, pose));
    s.task = t;
    s.pose = pose;
    return s;
  };
  if (main) {
    d.shapes.push_back(place(Role::GoalGhost, task.goal));
    if (opt.current) d.shapes.push_back(place(Role::StartGhost, task.start));
  }
  Pose2 at = (main && opt.current) ? *opt.current : task.start;
  Role role = (!opt.selected.empty() && opt.selected == obj->id) ? Role::SelectedObject : Role::Object;
  solids.push_back(place(role, at));
}

} // namespace

SceneDrawing drawScene(const Scene& scene, const SceneViewOptions& opt) {
  SceneDrawing d;
  d.workspace = scene.workspace;
  const Box2& w = scene.workspace;
  if (opt.grid_spacing > 0) {
    for (double x = w.xmin + opt.grid_spacing; x < w.xmax - 1e-9; x += opt.grid_spacing)
      d.grid.push_back({{x, w.ymin}, {x, w.ymax}, Role::InchGrid});
    for (double y = w.ymin + opt.grid_spacing; y < w.ymax - 1e-9; y += opt.grid_spacing)
      d.grid.push_back({{w.xmin, y}, {w.xmax, y}, Role::InchGrid});
  }
  for (size_t i = 0; i < scene.obstacles.size(); ++i) {
    const Obstacle& o = scene.obstacles[i];
    Role role = (!opt.selected.empty() && opt.selected == o.id) ? Role::SelectedObject : Role::Obstacle;
    DrawShape s = shapeOf(o.id, role, o.polygon);
    s.obstacle = int(i);
    d.shapes.push_back(std::move(s));
  }
  std::vector<DrawShape> solids;
  const int nt = int(scene.tasks.size());
  const int main = (opt.task >= 0 && opt.task < nt) ? opt.task : (nt > 0 ? 0 : -1);
  for (int t = 0; t < nt; ++t) {
    if (t == main) continue;
    if (!opt.other_tasks) continue;
    // an object shared by several tasks is drawn once, for the shown task
    if (main >= 0 && scene.tasks[size_t(t)].object == scene.tasks[size_t(main)].object) continue;
    addTask(scene, t, opt, false, d, solids);
  }
  if (main >= 0) addTask(scene, main, opt, true, d, solids);
  for (DrawShape& s : solids) d.shapes.push_back(std::move(s));
  return d;
}

std::vector<DrawLine> drawPath(const std::vector<Pose2>& path) {
  std::vector<DrawLine> out;
  for (size_t i = 1; i < path.size(); ++i)
    out.push_back({{path[i - 1].x, path[i - 1].y}, {path[i].x, path[i].y}, Role::Path});
  return out;
}

int pickShape(const SceneDrawing& d, Vec2 p) {
  int best = -1;
  for (size_t i = 0; i < d.shapes.size(); ++i) {
    const DrawShape& s = d.shapes[i];
    if (s.role == Role::StartGhost) continue;
    if (pointInPolygon(s.polygon, p)) {
      // later shapes are drawn on top; objects come after obstacles
      best = int(i);
    }
  }
  return best;
}

} // namespace lcnp
