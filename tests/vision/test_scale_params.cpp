// The recognizer's parameters come from the frame's pixel size and the model's size
// (core/vision/scale_params.h): the same code finds the thesis's parts in frames of 1 mm, 2.5 mm and
// 5 mm pixels (§5.4's quantized frames) within a tolerance tied to the pixel size, and says "not
// found" — rather than giving a wrong pose — when the part is out of view, hidden or another part.
#include "fixtures.h"
#include "core/scene/scene_io.h"
#include "core/vision/library.h"
#include "core/vision/scale_params.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cstdio>

using namespace lcnp;
using namespace lcnp::testing;

namespace {

const double kPixels[] = {0.001, 0.0025, 0.005};

// A recognizer for one part of the parts scene, set up from the camera's scale only.
struct OnePart {
  Scene scene = partsScene();
  SyntheticCamera cam;
  VisionParams vp;
  HoughRecognizer rec;
  std::string id;
  OnePart(double pixel_m, const std::string& part) : cam(pixelSizeCamera(scene.workspace, pixel_m)), id(part) {
    vp = sceneVisionParams(scene, cam.calib, {id});
    rec = HoughRecognizer(vp.hough);
    for (const Model& m : modelsFromScene(scene, cam.calib, vp))
      if (m.name == id) rec.addModel(m);
  }
  std::optional<Pose2> find(const cv::Mat& img) {
    for (const Detection& d : rec.locate(img))
      if (d.model == id) return imageToTablePose(cam.calib, d.pose);
    return std::nullopt;
  }
  // The stated tolerance: half a pixel plus half a millimetre in position; in θ, the angle one pixel
  // subtends at the part's radius (at least 1°), modulo its symmetry.
  double posTol() const { return 0.5 * pixelM() + 0.0005; }
  double thetaTol() const {
    const VisionScale s = sceneVisionScale(scene, cam.calib, {id});
    return std::max(degToRad(1.0), std::atan(1.0 / s.model_radius_px));
  }
  double pixelM() const { return sceneVisionScale(scene, cam.calib, {id}).pixel_m; }
  double period() const { return id == "square" ? kTwoPi / 4 : id == "bar" ? kTwoPi / 2 : kTwoPi; }
};

std::vector<PlacedObject> only(const std::vector<PlacedObject>& all, const std::string& id) {
  for (const PlacedObject& p : all)
    if (p.id == id) return {p};
  return {};
}

} // namespace

TEST(ScaleParams, TheThesisCameraGetsTheThesisParameters) {
  const Scene s = partsScene();
  const SyntheticCamera cam = defaultSyntheticCamera(s.workspace);  // 512 × 484, 1 px per mm
  const VisionParams v = sceneVisionParams(s, cam.calib, {"l-shape"});
  EXPECT_EQ(v.hough.features.levels, 3);
  EXPECT_EQ(v.hough.theta_step_deg, (std::vector<int>{1, 2, 4}));
  EXPECT_DOUBLE_EQ(v.hough.features.smooth_sigma, 1.0);
  EXPECT_EQ(v.hough.hint_window_px, 20);
  EXPECT_EQ(v.model.min_row_entries, 4);
  ASSERT_EQ(v.model.row_bin_deg.size(), 3u);
  EXPECT_EQ(v.model.row_bin_deg[0], 2.f);
  EXPECT_EQ(v.model.row_bin_deg[1], 3.f);
  EXPECT_NEAR(v.model.row_bin_deg[2], 4.5f, 0.5f) << "the 1 in edge is 6 px at 1/4 resolution";
  EXPECT_NEAR(v.model_blur_px, 0.8, 1e-6);
  EXPECT_DOUBLE_EQ(v.hough.min_score, 0.6);
  EXPECT_NEAR(v.mask_width_px, 5.0, 1e-6);
  EXPECT_DOUBLE_EQ(v.hough.features.rel_threshold, 1.75);
  EXPECT_DOUBLE_EQ(v.hough.features.abs_threshold, 25.0);
}

TEST(ScaleParams, CoarserPixelsGetFewerLevelsWiderCellsAndAHintWindowOfTheSameReach) {
  const Scene s = partsScene();
  int last_levels = 4, last_step = 0;
  for (double px : kPixels) {
    const SyntheticCamera cam = pixelSizeCamera(s.workspace, px);
    const VisionParams v = sceneVisionParams(s, cam.calib, {"l-shape"});
    EXPECT_LE(v.hough.features.levels, last_levels) << px;
    EXPECT_GE(v.hough.theta_step_deg[0], last_step) << px;
    EXPECT_EQ(int(v.hough.theta_step_deg.size()), v.hough.features.levels);
    EXPECT_NEAR(v.hough.hint_window_px * px, kHintReachM, std::max(0.5 * px, 6 * px - kHintReachM)) << px;
    last_levels = v.hough.features.levels;
    last_step = v.hough.theta_step_deg[0];
  }
  EXPECT_EQ(last_levels, 1) << "a 5 mm frame shows the L 9 px in radius: no coarser level holds it";
  EXPECT_GT(last_step, 1);
}

TEST(ScaleParams, FindsEachPartAtOneTwoAndAHalfAndFiveMillimetrePixelsWithinAPixelTolerance) {
  for (double px : kPixels)
    for (const char* part : {"l-shape", "triangle", "square", "bar"}) {
      OnePart r(px, part);
      double worst_pos = 0, worst_th = 0;
      for (unsigned seed : {1u, 2u, 3u, 4u, 5u, 6u}) {
        const auto poses = only(randomPoses(r.scene, seed), part);
        ASSERT_EQ(poses.size(), 1u);
        const cv::Mat img = renderFrame(r.cam, r.scene, poses, seed);
        const auto got = r.find(img);
        ASSERT_TRUE(got.has_value()) << part << " at " << px * 1000 << " mm pixels, seed " << seed;
        const double e = std::hypot(got->x - poses[0].pose.x, got->y - poses[0].pose.y);
        const double t = angleErrMod(got->theta, poses[0].pose.theta, r.period());
        EXPECT_LE(e, r.posTol()) << part << " at " << px * 1000 << " mm, seed " << seed;
        EXPECT_LE(t, r.thetaTol()) << part << " at " << px * 1000 << " mm, seed " << seed;
        worst_pos = std::max(worst_pos, e);
        worst_th = std::max(worst_th, t);
      }
      std::printf("{\"pixel_mm\": %.1f, \"part\": \"%s\", \"worst_mm\": %.2f, \"tol_mm\": %.2f, \"worst_deg\": %.2f, \"tol_deg\": %.2f}\n",
                  px * 1000, part, worst_pos * 1000, r.posTol() * 1000, radToDeg(worst_th), radToDeg(r.thetaTol()));
    }
}

TEST(ScaleParams, APartOutOfViewIsNotFoundAtAnyPixelSize) {
  for (double px : kPixels) {
    OnePart r(px, "l-shape");
    // off the table: beyond the frame's edge (the workspace plus its 4-pixel margin)
    const std::vector<PlacedObject> away{{"l-shape", {r.scene.workspace.xmax + 0.15, 0.2, 0.3}}};
    EXPECT_FALSE(r.find(renderFrame(r.cam, r.scene, away, 3)).has_value()) << px;
    EXPECT_FALSE(r.find(renderFrame(r.cam, r.scene, {}, 4)).has_value()) << "an empty table, " << px;
  }
}

TEST(ScaleParams, AHiddenPartIsNotFoundAndAHalfHiddenOneIsFoundRightOrNotAtAll) {
  for (double px : kPixels) {
    OnePart r(px, "l-shape");
    for (unsigned seed : {1u, 2u, 3u}) {
      const auto poses = only(randomPoses(r.scene, seed), "l-shape");
      cv::Mat img = renderFrame(r.cam, r.scene, poses, seed);
      const Vec2 c = tableToImage(r.cam.calib, {poses[0].pose.x, poses[0].pose.y});
      const double rad_px = maxRadius(r.scene.findObject("l-shape")->polygon) / px;
      // a hand over the part: a disc of table brightness over all of it
      cv::Mat hidden = img.clone();
      cv::circle(hidden, cv::Point(int(std::lround(c.x)), int(std::lround(c.y))), int(std::ceil(rad_px + 2)), cv::Scalar(200), cv::FILLED);
      EXPECT_FALSE(r.find(hidden).has_value()) << "hidden, " << px * 1000 << " mm, seed " << seed;
      // half of it covered by a dark bar (the arm): found within the tolerance, or reported missing
      cv::Mat half = img.clone();
      cv::rectangle(half, cv::Point(int(c.x - rad_px - 2), int(c.y - rad_px - 2)), cv::Point(int(c.x), int(c.y + rad_px + 2)),
                    cv::Scalar(60), cv::FILLED);
      if (auto got = r.find(half)) {
        EXPECT_LE(std::hypot(got->x - poses[0].pose.x, got->y - poses[0].pose.y), r.posTol())
            << "half hidden, " << px * 1000 << " mm, seed " << seed;
        EXPECT_LE(angleErrMod(got->theta, poses[0].pose.theta, kTwoPi), r.thetaTol());
      }
    }
  }
}

TEST(ScaleParams, AnotherPartInViewIsNotTakenForTheOneLookedFor) {
  for (double px : kPixels) {
    OnePart r(px, "l-shape");
    for (unsigned seed : {1u, 2u}) {
      for (const char* other : {"triangle", "bar"}) {
        const auto poses = only(randomPoses(r.scene, seed), other);
        EXPECT_FALSE(r.find(renderFrame(r.cam, r.scene, poses, seed)).has_value())
            << "the " << other << " taken for the L, " << px * 1000 << " mm, seed " << seed;
      }
    }
  }
}

TEST(ScaleParams, APegInItsHoleKeepsEnoughEdgesOffTheObstacleMaskAtEveryPixelSize) {
  // the library's peg-in-hole: a 1 in peg in a 1.5 in hole, 6.35 mm from each wall; the mask is 5 mm across on the
  // table (5 px at 1 mm), so at 5 mm pixels it is one pixel wide and the peg's edges stay off it
  const Scene s = loadScene(resolveScenePath("peg-in-hole"));
  for (double px : kPixels) {
    const SyntheticCamera cam = pixelSizeCamera(s.workspace, px);
    const VisionParams vp = sceneVisionParams(s, cam.calib, {"peg"});
    HoughRecognizer rec(vp.hough);
    rec.addModel(modelsFromScene(s, cam.calib, vp).front());
    rec.setStaticMask(obstacleEdgeMask(s, cam.calib, vp.mask_width_px));
    for (double y : {0.30, 0.34, 0.35, 0.36, 0.3937}) {  // outside, at the entry, half in, all in
      const Pose2 p{0.2286, y, kPi / 2};
      const cv::Mat img = renderFrame(cam, s, {{"peg", p}}, 7);
      PoseHints h{{"peg", tableToImagePose(cam.calib, Pose2{p.x + 0.006, p.y - 0.006, p.theta + 0.08})}};  // the last pose
      const auto d = rec.locate(img, h);
      ASSERT_EQ(d.size(), 1u) << px * 1000 << " mm, y " << y;
      const Pose2 t = imageToTablePose(cam.calib, d[0].pose);
      EXPECT_LE(std::hypot(t.x - p.x, t.y - p.y), 0.5 * px + 0.0005) << px * 1000 << " mm, y " << y;
    }
  }
}
