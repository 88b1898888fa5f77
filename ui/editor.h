#pragma once
// Scene edits of the studio's editor as plain functions on a Scene, and the undo/redo stack
// (snapshots of the whole scene: scenes are small, and every edit undoes the same way).
#include "core/scene/scene.h"

#include <optional>
#include <string>
#include <vector>

namespace lcnp::ui {

class EditHistory {
 public:
  /// Records the state before an edit; clears the redo list.
  void push(const Scene& before);
  /// Swaps `current` with the previous state; false when there is none.
  bool undo(Scene& current);
  bool redo(Scene& current);
  bool canUndo() const { return !undo_.empty(); }
  bool canRedo() const { return !redo_.empty(); }
  void clear() { undo_.clear(); redo_.clear(); }

 private:
  std::vector<Scene> undo_, redo_;
  static constexpr size_t kMax = 200;
};

/// An id not used by any obstacle or object, "<base>-<n>".
std::string freshId(const Scene& s, const std::string& base);
/// Adds a library shape as an obstacle with its centroid at `pose`; returns the new id.
std::string addShapeObstacle(Scene& s, const std::string& shape, const Pose2& pose);
/// Adds a wall obstacle; returns the new id.
std::string addWall(Scene& s, Vec2 from, Vec2 to, double thickness);
/// Moves obstacle `index` by d (walls keep their segment in step).
void translateObstacle(Scene& s, int index, Vec2 d);
/// Turns obstacle `index` by dtheta about its area centroid.
void rotateObstacle(Scene& s, int index, double dtheta);
/// Removes the obstacle or the object (with its tasks) of that id; false when none has it.
bool deleteById(Scene& s, const std::string& id);
/// Copies the obstacle of that id one inch to the right and up; returns the new id ("" when none).
std::string duplicateObstacle(Scene& s, const std::string& id);
/// Checks an outline drawn vertex by vertex: at least 3 vertices, no self-intersection, non-zero
/// area, inside the workspace. Turns a clockwise outline counter-clockwise. Returns why it is refused.
std::optional<std::string> checkDrawnPolygon(Loop& outline, const Box2& workspace);
/// Would the edge from the last vertex to `next` cross an earlier edge of the open outline?
bool nextEdgeCrosses(const Loop& open, Vec2 next);
/// Adds a checked outline as an obstacle ("polygon-<n>"); returns its id.
std::string addPolygonObstacle(Scene& s, const Loop& outline);
/// Sets the shape of the task's object from the library.
void setObjectShape(Scene& s, int task, const std::string& shape);

} // namespace lcnp::ui
