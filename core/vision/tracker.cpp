#include "core/vision/tracker.h"

#include <cmath>

namespace lcnp {

ImagePose nearestEquivalent(const Model& m, const ImagePose& d, double ref) {
  if (m.symmetry_order == 1) return d;
  if (m.symmetry_order == 0) return d;  // a disc: θ carries no information
  double period = kTwoPi / m.symmetry_order;
  double k = std::round((ref - d.theta) / period);
  double theta = d.theta + k * period;
  // turn the reference point about the symmetry centre along with θ (rows-down rotation by −θ)
  auto place = [&](double th, double& x, double& y) {
    double c = std::cos(-th), s = std::sin(-th);
    x = c * m.sym_cx - s * m.sym_cy;
    y = s * m.sym_cx + c * m.sym_cy;
  };
  double ax, ay, bx, by;
  place(d.theta, ax, ay);
  place(theta, bx, by);
  return {d.x + ax - bx, d.y + ay - by, theta};
}

std::vector<Detection> PoseTracker::update(const cv::Mat& gray) {
  std::vector<Detection> dets = rec_.locate(gray, last_);
  PoseHints next;
  for (Detection& d : dets) {
    auto it = last_.find(d.model);
    if (it != last_.end())
      for (const Model& m : rec_.models())
        if (m.name == d.model) {
          d.pose = nearestEquivalent(m, d.pose, it->second.theta);
          d.outline = placeOutline(m, d.pose);
        }
    next[d.model] = d.pose;
  }
  last_ = std::move(next);
  return dets;
}

} // namespace lcnp
