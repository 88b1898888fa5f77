#include "core/scene/scene.h"

namespace lcnp {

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
