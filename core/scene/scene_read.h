#pragma once
// Readers for the pieces the scene formats share (lcnp-scene, lcnp-car-scene): poses and obstacles,
// with the JSON pointer of every error.
#include "core/scene/json_read.h"
#include "core/scene/scene.h"

#include <nlohmann/json.hpp>

#include <string>

namespace lcnp::jsonread {

/// {"x", "y", "theta_deg"}; other keys are an error when `strict` (else a warning).
Pose2 readPose(const Reader& r, const nlohmann::json& j, const std::string& path, bool strict);
/// {"id"?, "polygon" | "wall": {"from", "to", "thickness"?}}: a missing id becomes "obstacle-<index>",
/// a wall without thickness gets `default_thickness` metres.
Obstacle readObstacle(const Reader& r, const nlohmann::json& j, const std::string& path, size_t index, bool strict,
                      double default_thickness);

} // namespace lcnp::jsonread
