#pragma once
// The scene (DESIGN.md "Units and files"): workspace, obstacles, movable objects, tasks, error models.
// Internally SI (metres, radians); the JSON file uses metres and degrees (see docs/scene-format.md).
#include "core/geom/polygon.h"

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace lcnp {

constexpr double kDefaultWallThickness = 0.0254;  // one inch: a wall given without a thickness

struct Wall {
  Vec2 from, to;
  double thickness = kDefaultWallThickness;
};

/// A static obstacle: a polygon (table frame) or a wall; `polygon` always holds the shape (a wall's
/// rectangle), `wall` remembers that it was given as a wall so it saves back the same way.
struct Obstacle {
  std::string id;
  Polygon polygon;
  std::optional<Wall> wall;
};

/// The obstacles' shapes (a wall's rectangle), in order: what the C-space and the colliders take.
std::vector<Polygon> obstaclePolygons(const std::vector<Obstacle>& obstacles);

/// How the support forces of a pushed object are modelled (§4.2.1).
enum class SupportKind { Hull, Random3, Points };
struct SupportModel {
  SupportKind kind = SupportKind::Hull;
  std::vector<Vec2> points;     // object frame, for Points
  std::vector<double> weights;  // same length as points, for Points
};

/// A movable object. Its polygon is in the object frame with the area centroid at the origin.
struct Object {
  std::string id;
  std::string shape;  // library shape id when it came from assets/shapes/, else empty
  Polygon polygon;
  std::optional<SupportModel> support;  // default: the scene's/engine's default
  std::optional<double> mu_contact;     // pusher–object friction
  double height = 0.0254;               // for the arm's safe approach height
  Vec2 file_offset;  // where the centroid sat in the file's coordinates (inline polygons), so a save writes them back
};

struct Tolerance {
  double position = 0.005;          // metres
  double theta = degToRad(6.0);     // radians
};

struct Task {
  std::string id;
  std::string object;  // Object id
  Pose2 start, goal;   // table frame, radians
  Tolerance tolerance;
  std::string label;   // what makes the task hard, one of taskLabels(); empty = unlabelled
};

/// The task labels of the library (issue #15), in their canonical order: "free-space", "wall-slide",
/// "gap", "corner", "peg-in-hole", "clutter" (docs/scene-format.md says what each means).
const std::vector<std::string>& taskLabels();
/// Whether `label` is one of taskLabels().
bool isTaskLabel(const std::string& label);

/// Error models of SimWorld; thesis defaults §4.2.2.
struct ErrorModel {
  double push_direction = degToRad(10.0);  // uniform in ±this, radians
  double position = 0.01;                  // radius of the sensing ball, metres
  double theta = degToRad(10.0);           // uniform in ±this, radians
};

struct GridSize {
  int nx = 128, ny = 128, nt = 60;
};

struct Scene {
  std::string name;
  std::string description;  // optional free text
  Box2 workspace{0, 0, 0.4572, 0.4572};
  GridSize grid;
  std::vector<Obstacle> obstacles;
  std::vector<Object> objects;
  std::vector<Task> tasks;
  ErrorModel errors;
  std::string camera_json;  // raw JSON of the optional "camera" key (calibration), parsed by core/vision
  std::string source_file;  // where it was loaded from, for messages; not saved
  std::vector<std::string> warnings;  // tolerated oddities found on load (unknown nested keys); not saved

  const Object* findObject(const std::string& id) const;
  const Task* findTask(const std::string& id) const;
};

} // namespace lcnp
