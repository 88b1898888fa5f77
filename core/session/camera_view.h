#pragma once
// The camera panel's content as plain data (no OpenCV in the header): the frame, what the
// recognizer found in it, and the calibration to map a click back to the table.
#include "core/exec/world.h"
#include "core/geom/vec2.h"

#include <nlohmann/json.hpp>

#include <memory>
#include <string>
#include <vector>

namespace lcnp {

struct CameraView {
  std::string source;                      // "synthetic" (the scene rendered from below) or "rig"
  std::shared_ptr<const GrayImage> frame;  // null when there is no scene or no frame yet
  /// One per object found: {"model", "x_px", "y_px", "theta_deg", "score", "ambiguous",
  /// "symmetry_order", "outline_px", and "x_m", "y_m", "theta_table_deg"} (core/vision detectionToJson).
  nlohmann::json detections = nlohmann::json::array();
  /// {"image_size": [w, h], "points": [{"table": [x, y], "image": [u, v]}…], "image_to_table": 3×3,
  ///  "table_to_image": 3×3, "mirrored": bool}
  nlohmann::json calibration = nlohmann::json::object();
  double detect_ms = 0;
  std::string message;                     // why there is no frame, or a recognizer error
};

/// The view as JSON (without pixels): {"source", "width", "height", "stamp_s", "detections",
/// "calibration", "detect_ms", "message"}.
nlohmann::json toJson(const CameraView& v);
/// The frame as PNG bytes (empty when there is no frame).
std::vector<uint8_t> framePng(const CameraView& v);
/// Table coordinates (metres) under an image pixel, through the view's calibration.
Vec2 imageToTable(const CameraView& v, Vec2 pixel);

} // namespace lcnp
