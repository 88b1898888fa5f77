#pragma once
// Edits of a scene's obstacles and objects as plain functions, shared by the Session's scene-edit
// commands (core/session/command_scene.cpp) and the studio's editor (ui/editor.h).
#include "core/scene/scene.h"

#include <string>

namespace lcnp {

/// An id not used by any obstacle or object, "<base>-<n>".
std::string freshId(const Scene& s, const std::string& base);
/// The obstacle of that id, or null.
Obstacle* findObstacle(Scene& s, const std::string& id);
/// Moves an obstacle by d (a wall keeps its segment in step).
void translateObstacle(Obstacle& o, Vec2 d);
/// Turns an obstacle by dtheta about its area centroid (a wall's segment turns with it).
void rotateObstacle(Obstacle& o, double dtheta);
/// Removes the object of that id and the tasks that push it; false when there is none.
bool removeObject(Scene& s, const std::string& id);

} // namespace lcnp
