#pragma once
// Car scene files (docs/car.md): the workspace, the car, obstacles (polygons or walls as in scene
// files), start, goal and goal tolerance. Metres and degrees with explicit keys; bad input throws
// InputError(file, JSON pointer, reason).
#include "core/car/car_model.h"
#include "core/scene/scene.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace lcnp {

/// The goal set: poses within `position` metres and `theta` radians of the goal pose.
struct GoalTolerance {
  double position = 0.3;
  double theta = degToRad(6.0);
  bool contains(const Pose2& goal, const Pose2& q) const;
};

struct CarScene {
  std::string name;
  std::string description;
  Box2 workspace{0, 0, 20, 12};
  CarParams car;
  std::vector<Obstacle> obstacles;
  Pose2 start, goal;
  GoalTolerance tolerance;
  std::string source_file;  // for messages; not saved

  std::vector<Polygon> obstaclePolygons() const;
};

/// Reads and validates a car scene file.
CarScene loadCarScene(const std::string& path);
/// Parses text (malformed JSON is reported with line and column).
CarScene parseCarSceneText(const std::string& text, const std::string& file_for_messages);
/// Validates a parsed document: keys, numbers, car dimensions, obstacle polygons, and that the car at
/// the start and at the goal lies inside the workspace and clear of every obstacle.
CarScene parseCarScene(const nlohmann::json& j, const std::string& file_for_messages);
nlohmann::json carSceneToJson(const CarScene& s);
/// Writes the scene with writeFileAtomic.
void saveCarScene(const CarScene& s, const std::string& path);

/// True for a JSON object whose "format" is lcnp-car-scene/1: the one test that tells a car scene
/// from a pushing scene.
bool isCarSceneJson(const nlohmann::json& j);
/// assets/car/<name>.json (whether or not it exists).
std::string carLibraryPath(const std::string& name);
/// True when `path_or_name` names a car scene: a file whose "format" is lcnp-car-scene/1, or a name
/// in assets/car/ that is not also a pushing environment (those win). Never throws.
bool isCarSceneRef(const std::string& path_or_name);

/// Names of the car scenes in assets/car/, sorted.
std::vector<std::string> listCarScenes();
/// A path to an existing file, or a name like "parallel-park" → assets/car/parallel-park.json.
std::string resolveCarScenePath(const std::string& arg);

} // namespace lcnp
