#pragma once
// The recognizer's scale-dependent parameters, derived from the frame's pixel size and the model's
// size instead of tuned per frame size (§5.4: the thesis's frames had 5 mm pixels, its 512 × 484
// camera about 1 mm). What depends on scale, and how (docs/vision.md, "Parameters from the scale"):
//   pyramid levels      the coarsest level keeps the model at least kMinCoarseRadiusPx in radius
//   smoothing σ         1 px (the thesis's) on a part of the thesis's size in pixels, less on a
//                       smaller one (corners survive), never below 0.5 px (noise)
//   model blur          the optics' blur, 0.8 mm on the table, in pixels
//   θ cells             one pixel of arc at the model's radius, doubled per level
//   table-row width     the staircase of an edge quantized at this size tilts gradients by up to
//                       atan(1/edge length in px): rows are at least that wide
//   histogram filter    rows of ≤ 3 entries are dropped (the thesis) unless the model has too few
//                       edge points per edge for it
//   hint window         the largest push (kHintReachM on the table) in pixels
//   obstacle mask       kMaskWidthM across on the table (a part in a hole 6 mm wider keeps its edges)
//   minimum score       0.6 of the edges confirmed within 1 px on a model ≥ 30 px in radius, rising
//                       to 0.8 at ≤ 10 px (chance confirmations of a wrong pose grow as it shrinks)
// The edge thresholds (175 % of the mean gradient, 25 grey levels a pixel) are ratios and grey levels
// per pixel; they do not depend on the pixel size and stay the thesis's.
#include "core/vision/calibration.h"
#include "core/vision/recognizer.h"

namespace lcnp {

/// How a camera sees an object: metres per pixel near a table point and the object's radius in pixels.
struct VisionScale {
  double pixel_m = 0.001;        // metres per pixel (the square root of the calibration's local area scale)
  double model_radius_px = 45;   // largest distance of the object's outline from its area centroid, pixels
  double min_edge_px = 25;       // its shortest outline edge, pixels
};

/// The scale of `objectFrame` (object frame, metres) seen through `c` at table point `at`.
VisionScale visionScale(const Calibration& c, Vec2 at, const Polygon& objectFrame);
/// The scale of the smallest of `objects` (the one the parameters must still serve).
VisionScale visionScaleOf(const Calibration& c, Vec2 at, const std::vector<Polygon>& objects);

struct VisionParams {
  ModelParams model;
  HoughParams hough;
  double model_blur_px = 0.8;    // buildModelFromPolygon's blur_sigma
  double mask_width_px = 5.0;    // obstacleEdgeMask's line width: kMaskWidthM, at least 1 px
};

constexpr double kMinCoarseRadiusPx = 10.0;  // a model smaller than this at a level votes too sparsely
constexpr double kOpticsBlurM = 0.0008;      // the camera's blur on the table (σ, metres)
constexpr double kHintReachM = 0.02;         // how far the biased search looks around the last pose
constexpr double kMaskWidthM = 0.005;        // the static obstacles' edge mask, across (5 px at 1 mm)

/// The parameters for models and frames at this scale (the thesis's at 1 mm pixels and its L).
VisionParams visionParamsFor(const VisionScale& s);

} // namespace lcnp
