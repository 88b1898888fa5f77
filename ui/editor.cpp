#include "ui/editor.h"

#include "core/scene/scene_io.h"

#include <algorithm>

namespace lcnp::ui {

Obstacle shapeObstacle(const Scene& s, const std::string& shape, const Pose2& pose) {
  Obstacle o;
  o.polygon = transformed(loadShape(shape), pose);
  o.id = freshId(s, shape);
  return o;
}

Obstacle wallObstacle(const Scene& s, Vec2 from, Vec2 to, double thickness) {
  Obstacle o;
  o.id = freshId(s, "wall");
  o.wall = Wall{from, to, thickness};
  o.polygon.outer = wallRectangle(from, to, thickness);
  return o;
}

Obstacle polygonObstacle(const Scene& s, const Loop& outline) {
  Obstacle o;
  o.id = freshId(s, "polygon");
  o.polygon.outer = outline;
  return o;
}

std::optional<Obstacle> duplicateOf(const Scene& s, const std::string& id) {
  for (const Obstacle& o : s.obstacles) {
    if (o.id != id) continue;
    Obstacle copy = o;
    std::string base = id;
    // "block-3" duplicates as "block-4", not "block-3-1"
    if (auto dash = base.rfind('-'); dash != std::string::npos && dash + 1 < base.size() &&
                                     std::all_of(base.begin() + long(dash) + 1, base.end(), ::isdigit))
      base = base.substr(0, dash);
    copy.id = freshId(s, base);
    translateObstacle(copy, {0.0254, 0.0254});
    return copy;
  }
  return std::nullopt;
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

} // namespace lcnp::ui
