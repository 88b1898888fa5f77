#pragma once
// Scene files (docs/scene-format.md): JSON load with validation, save, the shape library and the
// environment library under assets/. Every bad input throws InputError(file, JSON pointer, reason).
#include "core/scene/scene.h"
#include "core/util/error.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace lcnp {

/// Reads and validates a scene file. Throws InputError(file, json_path, reason).
Scene loadScene(const std::string& path);
/// Parses scene text (malformed JSON is reported with line and column).
Scene parseSceneText(const std::string& text, const std::string& file_for_messages);
/// Validates an already-parsed document; `file_for_messages` only labels the errors.
Scene parseScene(const nlohmann::json& j, const std::string& file_for_messages);

/// The scene as a document in the scene format (object polygons written back in their file frame).
nlohmann::json sceneToJson(const Scene& s);
/// Writes the scene with writeFileAtomic (pretty, two-space indent).
void saveScene(const Scene& s, const std::string& path);

/// Checks a scene built in memory (an editor's) with the rules of the loader; throws InputError
/// with JSON pointers into the document sceneToJson would write.
void validateScene(const Scene& s);

/// A library shape from assets/shapes/<id>.json, normalized and centred on its area centroid.
Polygon loadShape(const std::string& id);
/// Ids of every shape in assets/shapes/, sorted.
std::vector<std::string> listShapes();
/// The shape file's "tags" (e.g. "l-shape", "non-convex", "hole"), empty when it has none.
std::vector<std::string> shapeTags(const std::string& id);
/// Names of every environment in assets/environments/, sorted.
std::vector<std::string> listEnvironments();
/// A path to an existing file, or a library name like "peg-in-hole" → assets/environments/peg-in-hole.json.
/// Throws InputError naming the available environments when neither exists.
std::string resolveScenePath(const std::string& arg);
/// Why `arg` names no scene: both libraries listed (pushing environments and car scenes,
/// assets/car/), the nearest name first as a suggestion (`peg_in_hole` → "did you mean 'peg-in-hole'?").
std::string unknownSceneReason(const std::string& arg);

/// Polygon loops as {"outer": [[x, y], ...], "holes": [[[x, y], ...], ...]}.
nlohmann::json polygonToJson(const Polygon& p);
/// An obstacle as a scene file writes it and the add_obstacle / set_obstacle commands take it:
/// {id, wall: {from, to, thickness}} for a wall, else {id, polygon}.
nlohmann::json obstacleToJson(const Obstacle& o);
/// Parses a polygon document; `file`/`path` label errors. Orientation is normalized.
Polygon polygonFromJson(const nlohmann::json& j, const std::string& file, const std::string& path);

/// Why an object placed at `pose` is not wholly inside the workspace (nullopt when it is).
std::optional<std::string> outsideWorkspace(const Polygon& objectLocal, const Pose2& pose, const Box2& ws);
/// Ids of the obstacles the object overlaps (touching counts) at `pose`.
std::vector<std::string> collidingObstacles(const Scene& s, const Polygon& objectLocal, const Pose2& pose);

} // namespace lcnp
