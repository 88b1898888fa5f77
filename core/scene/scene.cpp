#include "core/scene/scene.h"

#include <algorithm>

namespace lcnp {

const std::vector<std::string>& taskLabels() {
  static const std::vector<std::string> l = {"free-space", "wall-slide", "gap", "corner", "peg-in-hole", "clutter"};
  return l;
}

bool isTaskLabel(const std::string& label) {
  const auto& l = taskLabels();
  return std::find(l.begin(), l.end(), label) != l.end();
}

std::vector<Polygon> obstaclePolygons(const std::vector<Obstacle>& obstacles) {
  std::vector<Polygon> out;
  out.reserve(obstacles.size());
  for (const Obstacle& o : obstacles) out.push_back(o.polygon);
  return out;
}

const Object* Scene::findObject(const std::string& id) const {
  for (const Object& o : objects)
    if (o.id == id) return &o;
  return nullptr;
}

const Task* Scene::findTask(const std::string& id) const {
  for (const Task& t : tasks)
    if (t.id == id) return &t;
  return nullptr;
}

} // namespace lcnp
