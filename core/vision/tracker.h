#pragma once
// Following objects from frame to frame: each frame's search is biased by the last detections
// (§5.3.2.4), and a symmetric part's θ is carried on the branch nearest its last value, so a
// square turning past 90° keeps counting instead of jumping back (it stays flagged ambiguous).
#include "core/vision/recognizer.h"

namespace lcnp {

class PoseTracker {
public:
  explicit PoseTracker(HoughRecognizer& rec) : rec_(rec) {}
  /// Locates every model in the frame, biased by the last poses; forgets a model not found.
  std::vector<Detection> update(const cv::Mat& gray);
  /// Seeds the last pose of a model (e.g. the task's start pose seen through the calibration).
  void seed(const std::string& model, const ImagePose& pose) { last_[model] = pose; }
  void reset() { last_.clear(); }
  const PoseHints& lastPoses() const { return last_; }
private:
  HoughRecognizer& rec_;
  PoseHints last_;
};

/// The pose equivalent to `d` under its symmetry whose θ is nearest `ref` (d itself when none).
ImagePose nearestEquivalent(const Model& m, const ImagePose& d, double ref_theta);

} // namespace lcnp
