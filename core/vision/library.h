#pragma once
// Model libraries and plain-data output: models from a folder of images or from a scene's objects,
// the scene's calibration, and detections as JSON (what `lcnp locate`, the studio and the browser show).
#include "core/scene/scene.h"
#include "core/vision/recognizer.h"
#include "core/vision/scale_params.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace lcnp {

/// One model per PNG of `dir` (the file stem is its name), sorted by name. Throws InputError when
/// the folder is missing, has no PNG, or an image is unreadable or has no usable edge.
std::vector<Model> loadModelDir(const std::string& dir, const ModelParams& p = {});

/// The scene's "camera" calibration; the default synthetic camera (defaultSyntheticCamera) over its
/// workspace when the scene has none (`from_scene` tells which). Errors name the scene file.
Calibration sceneCalibration(const Scene& s, bool* from_scene = nullptr);

/// Models of the scene's objects, rendered through the calibration's local scale at the workspace
/// centre (so a model's θ = 0 is the object's table θ = 0, its reference point the area centroid).
std::vector<Model> modelsFromScene(const Scene& s, const Calibration& c, const ModelParams& p = {});
/// The same with parameters derived from the scale (visionParamsFor): its model parameters and blur.
std::vector<Model> modelsFromScene(const Scene& s, const Calibration& c, const VisionParams& v);

/// The scale the scene's camera sees its objects at (visionScaleOf at the workspace centre, over
/// `object_ids`, every object when empty). InputError when an id is not an object of the scene.
VisionScale sceneVisionScale(const Scene& s, const Calibration& c, const std::vector<std::string>& object_ids = {});
/// The recognizer's parameters for the scene's camera and objects: visionParamsFor(sceneVisionScale(...)).
VisionParams sceneVisionParams(const Scene& s, const Calibration& c, const std::vector<std::string>& object_ids = {});

/// The static obstacles' outlines drawn `width_px` wide into a calibration-sized mask, for
/// HoughRecognizer::setStaticMask (empty when the scene has no obstacle).
cv::Mat obstacleEdgeMask(const Scene& s, const Calibration& c, double width_px = 5.0);

/// {"model", "x_px", "y_px", "theta_deg", "score", "ambiguous", "symmetry_order", "outline_px",
///  and "x_m", "y_m", "theta_table_deg" when the table pose is known}.
nlohmann::json detectionToJson(const Detection& d);
nlohmann::json detectionsToJson(const std::vector<Detection>& ds);
/// The calibration's marks as {"table": [x, y], "image": [u, v]} plus the image size, for drawing.
nlohmann::json calibrationPointsJson(const Calibration& c);

} // namespace lcnp
