#include "ui/editor.h"

#include "core/scene/scene_io.h"

#include <algorithm>

namespace lcnp::ui {

void EditHistory::push(const Scene& before) {
  undo_.push_back(before);
  if (undo_.size() > kMax) undo_.erase(undo_.begin());
  redo_.clear();
}

bool EditHistory::undo(Scene& current) {
  if (undo_.empty()) return false;
  redo_.push_back(current);
  current = std::move(undo_.back());
  undo_.pop_back();
  return true;
}

bool EditHistory::redo(Scene& current) {
  if (redo_.empty()) return false;
  undo_.push_back(current);
  current = std::move(redo_.back());
  redo_.pop_back();
  return true;
}

std::string freshId(const Scene& s, const std::string& base) {
  for (int n = 1;; ++n) {
    std::string id = base + "-" + std::to_string(n);
    bool used = s.findObject(id) != nullptr;
    for (const Obstacle& o : s.obstacles) used = used || o.id == id;
    if (!used) return id;
  }
}

std::string addShapeObstacle(Scene& s, const std::string& shape, const Pose2& pose) {
  Obstacle o;
  o.id = freshId(s, shape);
  o.polygon = transformed(loadShape(shape), pose);
  s.obstacles.push_back(o);
  return o.id;
}

std::string addWall(Scene& s, Vec2 from, Vec2 to, double thickness) {
  Obstacle o;
  o.id = freshId(s, "wall");
  o.wall = Wall{from, to, thickness};
  o.polygon.outer = wallRectangle(from, to, thickness);
  s.obstacles.push_back(o);
  return o.id;
}

std::optional<std::string> checkDrawnPolygon(Loop& outline, const Box2& workspace) {
  if (outline.size() < 3) return "a polygon needs at least 3 vertices (got " + std::to_string(outline.size()) + ")";
  for (Vec2 p : outline)
    if (!workspace.contains(p)) return "a vertex lies off the table";
  if (auto why = loopProblem(outline)) return *why;
  if (signedArea(outline) < 0) std::reverse(outline.begin(), outline.end());
  return std::nullopt;
}

bool nextEdgeCrosses(const Loop& open, Vec2 next) {
  if (open.size() < 3) return false;
  const Vec2 a = open.back();
  // the edge may touch only its own start vertex: skip the last edge, which shares it
  for (size_t i = 0; i + 2 < open.size(); ++i)
    if (segmentsIntersect(open[i], open[i + 1], a, next)) {
      // closing on the first vertex touches the first edge at that vertex: allowed
      if (i == 0 && norm(next - open[0]) < 1e-12) continue;
      return true;
    }
  return false;
}

std::string addPolygonObstacle(Scene& s, const Loop& outline) {
  Obstacle o;
  o.id = freshId(s, "polygon");
  o.polygon.outer = outline;
  s.obstacles.push_back(o);
  return o.id;
}

void translateObstacle(Scene& s, int index, Vec2 d) {
  if (index < 0 || index >= int(s.obstacles.size())) return;
  Obstacle& o = s.obstacles[size_t(index)];
  o.polygon = translated(o.polygon, d);
  if (o.wall) {
    o.wall->from += d;
    o.wall->to += d;
  }
}

void rotateObstacle(Scene& s, int index, double dtheta) {
  if (index < 0 || index >= int(s.obstacles.size())) return;
  Obstacle& o = s.obstacles[size_t(index)];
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

bool deleteById(Scene& s, const std::string& id) {
  auto ob = std::find_if(s.obstacles.begin(), s.obstacles.end(), [&](const Obstacle& o) { return o.id == id; });
  if (ob != s.obstacles.end()) {
    s.obstacles.erase(ob);
    return true;
  }
  auto obj = std::find_if(s.objects.begin(), s.objects.end(), [&](const Object& o) { return o.id == id; });
  if (obj == s.objects.end()) return false;
  s.objects.erase(obj);
  s.tasks.erase(std::remove_if(s.tasks.begin(), s.tasks.end(), [&](const Task& t) { return t.object == id; }),
                s.tasks.end());
  return true;
}

std::string duplicateObstacle(Scene& s, const std::string& id) {
  for (size_t i = 0; i < s.obstacles.size(); ++i) {
    if (s.obstacles[i].id != id) continue;
    Obstacle copy = s.obstacles[i];
    std::string base = id;
    // "block-3" duplicates as "block-4", not "block-3-1"
    if (auto dash = base.rfind('-'); dash != std::string::npos && dash + 1 < base.size() &&
                                     std::all_of(base.begin() + long(dash) + 1, base.end(), ::isdigit))
      base = base.substr(0, dash);
    copy.id = freshId(s, base);
    s.obstacles.push_back(copy);
    translateObstacle(s, int(s.obstacles.size()) - 1, {0.0254, 0.0254});
    return s.obstacles.back().id;
  }
  return "";
}

void setObjectShape(Scene& s, int task, const std::string& shape) {
  if (task < 0 || task >= int(s.tasks.size())) return;
  for (Object& o : s.objects)
    if (o.id == s.tasks[size_t(task)].object) {
      o.polygon = loadShape(shape);
      o.shape = shape;
    }
}

} // namespace lcnp::ui
