#pragma once
// Image features of §5.3.2.1, shared by model building and recognition: a Gaussian smoothing, the
// 2 × 2 first-difference gradient, and the "interesting" points above 175 % of the mean gradient
// magnitude, thinned by the stencil that skips a point whose left, upper or upper-left neighbour is
// already interesting. A pyramid repeats them at 1/2 and 1/4 resolution (512×484 → 256×242 → 128×121).
#include <opencv2/core.hpp>

#include <vector>

namespace lcnp {

struct FeatureParams {
  double smooth_sigma = 1.0;    // pixels at full resolution, before the gradient
  double rel_threshold = 1.75;  // × the mean gradient magnitude (thesis: 175 %)
  double abs_threshold = 25.0;  // grey levels per pixel, floor (thesis: "roughly 25 units")
  int levels = 3;               // pyramid levels, full resolution included
};

/// An interesting point: the centre of its 2 × 2 stencil (x + ½, y + ½ in level pixels).
struct EdgePoint {
  float x, y;
  float angle_deg;  // gradient direction, [0, 360), image rows downwards, towards brighter
  float mag;
};

struct FeatureLevel {
  int scale = 1;           // level pixel u ↔ full-resolution pixel scale·u
  cv::Mat smooth;          // CV_32F
  cv::Mat gx, gy;          // CV_32F, (w−1) × (h−1); element (x, y) is the gradient at (x + ½, y + ½)
  float threshold = 0;     // the interesting-point threshold used
  std::vector<EdgePoint> points;
};

/// The pyramid of a grey image (CV_8U or CV_32F). `mask_border` pixels at each image edge give no
/// points (model images are padded by replication, whose edges are not object edges).
std::vector<FeatureLevel> buildFeatures(const cv::Mat& gray, const FeatureParams& p, int mask_border = 0);

/// Bilinear sample of a level's gradient at a point given in level pixels.
cv::Vec2f sampleGradient(const FeatureLevel& L, float x, float y);

} // namespace lcnp
