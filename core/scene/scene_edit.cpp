#include "core/scene/scene_edit.h"

#include <algorithm>

namespace lcnp {

std::string freshId(const Scene& s, const std::string& base) {
  for (int n = 1;; ++n) {
    std::string id = base + "-" + std::to_string(n);
    bool used = s.findObject(id) != nullptr;
    for (const Obstacle& o : s.obstacles) used = used || o.id == id;
    if (!used) return id;
  }
}

Obstacle* findObstacle(Scene& s, const std::string& id) {
  auto it = std::find_if(s.obstacles.begin(), s.obstacles.end(), [&](const Obstacle& o) { return o.id == id; });
  return it == s.obstacles.end() ? nullptr : &*it;
}

void translateObstacle(Obstacle& o, Vec2 d) {
  o.polygon = translated(o.polygon, d);
  if (o.wall) {
    o.wall->from += d;
    o.wall->to += d;
  }
}

void rotateObstacle(Obstacle& o, double dtheta) {
  const Vec2 c = areaCentroid(o.polygon);
  auto turn = [&](Vec2 p) { return c + rotate(p - c, dtheta); };
  for (Vec2& p : o.polygon.outer) p = turn(p);
  for (Loop& h : o.polygon.holes)
    for (Vec2& p : h) p = turn(p);
  if (o.wall) {
    o.wall->from = turn(o.wall->from);
    o.wall->to = turn(o.wall->to);
  }
}

bool removeObject(Scene& s, const std::string& id) {
  auto obj = std::find_if(s.objects.begin(), s.objects.end(), [&](const Object& o) { return o.id == id; });
  if (obj == s.objects.end()) return false;
  s.objects.erase(obj);
  s.tasks.erase(std::remove_if(s.tasks.begin(), s.tasks.end(), [&](const Task& t) { return t.object == id; }), s.tasks.end());
  return true;
}

} // namespace lcnp
