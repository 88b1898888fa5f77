// The peer: OpenCV's cv::GeneralizedHoughGuil (rotation 0…360°, scale fixed at 1) behind the
// Recognizer interface. Slow by design (seconds per frame); used by bench_vision.
#include "core/vision/recognizer.h"

#include <opencv2/imgproc.hpp>

#include <cmath>

namespace lcnp {

std::vector<Detection> GuilRecognizer::locate(const cv::Mat& gray, const PoseHints&) {
  std::vector<Detection> out;
  if (gray.empty()) return out;
  for (const Model& M : models_) {
    cv::Ptr<cv::GeneralizedHoughGuil> g = cv::createGeneralizedHoughGuil();
    g->setCannyLowThresh(p_.canny_low);
    g->setCannyHighThresh(p_.canny_high);
    g->setMinDist(p_.min_dist);
    g->setDp(1.0);
    g->setMaxBufferSize(1000);
    g->setXi(p_.xi);
    g->setLevels(p_.levels);
    g->setAngleEpsilon(1.0);
    g->setMinAngle(0.0);
    g->setMaxAngle(360.0);
    g->setAngleStep(p_.angle_step_deg);
    g->setAngleThresh(p_.angle_thresh);
    g->setMinScale(0.99);
    g->setMaxScale(1.015);
    g->setScaleStep(0.02);
    g->setScaleThresh(p_.scale_thresh);
    g->setPosThresh(p_.pos_thresh);
    g->setTemplate(M.image);
    std::vector<cv::Vec4f> pos;
    std::vector<cv::Vec3i> votes;
    g->detect(gray, pos, votes);
    if (pos.empty()) continue;
    size_t best = 0;
    for (size_t i = 1; i < pos.size(); ++i)
      if (i < votes.size() && votes[i][0] > votes[best][0]) best = i;
    // Guil's reference point is the template pixel (w/2, h/2) (integer division), ours ((w−1)/2, (h−1)/2)
    double thetaDisplayed = -pos[best][3] * kPi / 180.0;  // Guil turns rows-down (clockwise as displayed)
    double a = -thetaDisplayed, c = std::cos(a), s = std::sin(a);
    double ox = M.ref_x - M.image.cols / 2, oy = M.ref_y - M.image.rows / 2;
    cv::Mat edges;
    cv::Canny(M.image, edges, p_.canny_low, p_.canny_high);
    double n = std::max(1, cv::countNonZero(edges));
    Detection d;
    d.model = M.name;
    d.pose = {pos[best][0] + c * ox - s * oy, pos[best][1] + s * ox + c * oy, wrapPi(thetaDisplayed)};
    d.score = best < votes.size() ? std::min(1.0, votes[best][0] / n) : 0.0;
    if (d.score < p_.min_score) continue;
    d.symmetry_order = M.symmetry_order;
    d.ambiguous = M.symmetry_order != 1;
    d.outline = placeOutline(M, d.pose);
    out.push_back(std::move(d));
  }
  return out;
}

} // namespace lcnp
