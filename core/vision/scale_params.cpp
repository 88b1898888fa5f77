#include "core/vision/scale_params.h"

#include <algorithm>
#include <cmath>

namespace lcnp {

namespace {

// The largest divisor of 360 not above `deg` (at least 1): accumulator θ cells tile the circle.
int thetaCell(double deg) {
  int best = 1;
  for (int d = 1; d <= 45; ++d)
    if (360 % d == 0 && d <= deg) best = d;
  return best;
}

double shortestEdge(const Loop& l) {
  double m = 1e300;
  for (size_t i = 0; i < l.size(); ++i) m = std::min(m, norm(l[(i + 1) % l.size()] - l[i]));
  return m;
}

} // namespace

VisionScale visionScale(const Calibration& c, Vec2 at, const Polygon& objectFrame) {
  const cv::Matx22d J = tableToImageJacobian(c, at);
  const double px_per_m = std::sqrt(std::abs(cv::determinant(J)));
  VisionScale s;
  s.pixel_m = px_per_m > 0 ? 1.0 / px_per_m : 1.0;
  const Vec2 ctr = areaCentroid(objectFrame);
  double r = 0;
  for (Vec2 v : objectFrame.outer) r = std::max(r, norm(v - ctr));
  double e = shortestEdge(objectFrame.outer);
  for (const Loop& h : objectFrame.holes) e = std::min(e, shortestEdge(h));
  s.model_radius_px = r * px_per_m;
  s.min_edge_px = e * px_per_m;
  return s;
}

VisionScale visionScaleOf(const Calibration& c, Vec2 at, const std::vector<Polygon>& objects) {
  VisionScale best;
  bool first = true;
  for (const Polygon& p : objects) {
    VisionScale s = visionScale(c, at, p);
    if (first || s.model_radius_px < best.model_radius_px) best = s;
    first = false;
  }
  return best;
}

VisionParams visionParamsFor(const VisionScale& s) {
  VisionParams v;
  const double r = std::max(1.0, s.model_radius_px);
  // levels: halve while the model keeps kMinCoarseRadiusPx at the coarsest level (the thesis: 3 at 1 mm)
  int levels = 1;
  while (levels < 3 && r / double(1 << levels) >= kMinCoarseRadiusPx) ++levels;
  FeatureParams f;
  f.levels = levels;
  // the thesis's 1 px on its ~45 px L; a small part keeps its corners with less, noise needs 0.5 px
  f.smooth_sigma = std::clamp(r / 30.0, 0.5, 1.0);
  v.model.features = f;
  v.hough.features = f;
  v.model_blur_px = std::clamp(kOpticsBlurM / s.pixel_m, 0.0, 2.0);
  v.mask_width_px = std::max(1.0, kMaskWidthM / s.pixel_m);

  // θ cells: one pixel of arc at the model's radius, doubled per level (the thesis: 1°, 2°, 4°)
  const double arc_deg = 180.0 / kPi / r;
  v.hough.theta_step_deg.clear();
  v.model.row_bin_deg.clear();
  const float thesis_bin[3] = {2.f, 3.f, 4.f};
  for (int l = 0; l < levels; ++l) {
    const int step = thetaCell(arc_deg * (1 << l));
    v.hough.theta_step_deg.push_back(step);
    // a straight edge of n pixels quantized to the grid tilts its gradients by up to atan(1/n):
    // half that either side of a row's mean keeps one edge in one row
    const double edge_px = std::max(1.0, s.min_edge_px / double(1 << l));
    const double jitter_deg = 0.5 * std::atan(1.0 / edge_px) * 180.0 / kPi;
    v.model.row_bin_deg.push_back(float(std::max<double>({thesis_bin[l], jitter_deg, double(step)})));
  }
  // the histogram filter drops rows of n ≤ 3 (noisy vertex normals); an edge of under 8 points
  // would lose real rows with it, so then only single points go
  v.model.min_row_entries = s.min_edge_px >= 8 ? 4 : 2;
  v.hough.hint_window_px = std::max(6, int(std::lround(kHintReachM / s.pixel_m)));
  // an edge point counts as confirmed within 1 px, which on a small model is a large part of it: a
  // wrong pose (another dark shape, a part half hidden by the arm) confirms more points by chance,
  // so the score a model needs rises from the thesis-scale 0.6 (r ≥ 30 px) to 0.8 (r ≤ 10 px)
  v.hough.min_score = 0.6 + 0.2 * std::clamp((30.0 - r) / 20.0, 0.0, 1.0);
  return v;
}

} // namespace lcnp
