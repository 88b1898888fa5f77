#pragma once
// The table as plain data: shapes with roles (filled polygons, already triangulated), the inch grid
// and the workspace border. The GUI draws it with ImGui draw lists; the web sends it as JSON.
#include "core/scene/scene.h"
#include "core/view/palette.h"
#include "core/view/triangulate.h"

#include <optional>
#include <string>
#include <vector>

namespace lcnp {

struct DrawLine {
  Vec2 a, b;
  Role role = Role::Path;
};

struct DrawShape {
  std::string id;     // obstacle or object id
  Role role = Role::Obstacle;
  Polygon polygon;    // table frame
  std::vector<Triangle2> triangles;
  int obstacle = -1;  // index into scene.obstacles, or -1
  int task = -1;      // index into scene.tasks for objects and ghosts, or -1
  Pose2 pose;         // the placing pose for objects and ghosts
};

struct SceneViewOptions {
  int task = 0;                       // the task whose object, start and goal are shown
  std::string selected;               // id of the picked obstacle or object ("" = none)
  std::optional<Pose2> current;       // object pose during a run (start becomes a ghost)
  double grid_spacing = 0.0254;       // one inch
  // Also draw the other tasks' objects at their starts. Off by default: a library scene holds many
  // tasks (30 shapes x 20 over 7 environments), whose objects at their starts would cover the table.
  bool other_tasks = false;
};

struct SceneDrawing {
  Box2 workspace;
  std::vector<DrawLine> grid;     // Role::InchGrid
  std::vector<DrawShape> shapes;  // in drawing order: obstacles, ghosts, objects
};

/// Everything of the table view except the path and the run overlays.
SceneDrawing drawScene(const Scene& scene, const SceneViewOptions& opt);

/// The nominal path as segments between consecutive poses (Role::Path).
std::vector<DrawLine> drawPath(const std::vector<Pose2>& path);

/// Index of the topmost shape containing p (objects before obstacles), or -1.
int pickShape(const SceneDrawing& d, Vec2 p);

} // namespace lcnp
