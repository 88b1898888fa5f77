#include "core/scene/scene.h"

namespace lcnp {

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
