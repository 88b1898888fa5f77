#pragma once
// The studio editor's helpers: the obstacles its tools make (sent to the Session as add_obstacle
// commands; the Session's scene is the one the studio draws) and the checks of a drawn outline.
#include "core/scene/scene.h"
#include "core/scene/scene_edit.h"

#include <optional>
#include <string>

namespace lcnp::ui {

/// A library shape as an obstacle with its centroid at `pose`, with an id fresh in `s`.
/// InputError for an unknown shape.
Obstacle shapeObstacle(const Scene& s, const std::string& shape, const Pose2& pose);
/// A wall obstacle with an id fresh in `s`.
Obstacle wallObstacle(const Scene& s, Vec2 from, Vec2 to, double thickness);
/// A checked outline as an obstacle ("polygon-<n>").
Obstacle polygonObstacle(const Scene& s, const Loop& outline);
/// A copy of the obstacle of that id one inch to the right and up, with a fresh id ("block-3"
/// copies as "block-4"); none when there is no such obstacle.
std::optional<Obstacle> duplicateOf(const Scene& s, const std::string& id);
/// Checks an outline drawn vertex by vertex: at least 3 vertices, no self-intersection, non-zero
/// area, inside the workspace. Turns a clockwise outline counter-clockwise. Returns why it is refused.
std::optional<std::string> checkDrawnPolygon(Loop& outline, const Box2& workspace);
/// Would the edge from the last vertex to `next` cross an earlier edge of the open outline?
bool nextEdgeCrosses(const Loop& open, Vec2 next);

} // namespace lcnp::ui
