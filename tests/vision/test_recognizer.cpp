#include "fixtures.h"
#include "core/vision/tracker.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>

using namespace lcnp;
using namespace lcnp::testing;

namespace {

struct Rig {
  Scene scene = partsScene();
  SyntheticCamera cam = defaultSyntheticCamera(scene.workspace);
  HoughRecognizer rec;
  Rig() {
    for (const Model& m : sceneModels(scene, cam.calib)) rec.addModel(m);
  }
  ImagePose truthOf(const std::vector<PlacedObject>& poses, const std::string& id) const {
    for (const auto& p : poses)
      if (p.id == id) return tableToImagePose(cam.calib, p.pose);
    return {};
  }
};

// Checks every detection against the truth: ≤ 1 px and ≤ 1° (modulo the symmetry when ambiguous).
void expectPosesRight(const Rig& rig, const std::vector<PlacedObject>& poses, const std::vector<Detection>& dets,
                      const std::string& what) {
  EXPECT_EQ(dets.size(), poses.size()) << what;
  for (const Detection& d : dets) {
    ImagePose t = rig.truthOf(poses, d.model);
    EXPECT_LE(std::hypot(d.pose.x - t.x, d.pose.y - t.y), 1.0) << what << " " << d.model;
    bool symmetric = d.model == "square" || d.model == "bar";
    EXPECT_EQ(d.ambiguous, symmetric) << what << " " << d.model;
    double period = symmetric ? kTwoPi / d.symmetry_order : kTwoPi;
    EXPECT_LE(radToDeg(angleErrMod(d.pose.theta, t.theta, period)), 1.0) << what << " " << d.model;
    EXPECT_GE(d.score, 0.8) << what << " " << d.model;
    EXPECT_GE(d.outline.size(), 3u);
  }
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

TEST(HoughRecognizer, FindsTheFourPartsAtRandomPosesWithNoise8) {
  Rig rig;
  for (unsigned seed : {1u, 2u, 3u, 6u, 11u, 17u}) {
    auto poses = randomPoses(rig.scene, seed);
    ASSERT_EQ(poses.size(), 4u);
    cv::Mat img = renderFrame(rig.cam, rig.scene, poses, seed);
    expectPosesRight(rig, poses, rig.rec.locate(img), "seed " + std::to_string(seed));
  }
}

TEST(HoughRecognizer, EmptyTableGivesNoDetection) {
  Rig rig;
  for (uint64_t seed : {1, 2, 3}) {
    cv::Mat img = renderFrame(rig.cam, rig.scene, {}, seed);
    EXPECT_TRUE(rig.rec.locate(img).empty()) << "seed " << seed;
  }
}

TEST(HoughRecognizer, AbsentModelIsNotReportedOnTheOtherParts) {
  Rig rig;
  auto poses = randomPoses(rig.scene, 9);
  poses.erase(std::remove_if(poses.begin(), poses.end(), [](const PlacedObject& p) { return p.id == "square"; }), poses.end());
  cv::Mat img = renderFrame(rig.cam, rig.scene, poses, 9);
  auto dets = rig.rec.locate(img);
  for (const Detection& d : dets) EXPECT_NE(d.model, "square") << "score " << d.score;
  expectPosesRight(rig, poses, dets, "without the square");
}

TEST(HoughRecognizer, BiasedSearchFollowsTheLastPoseAndIsFast) {
  Rig rig;
  std::vector<double> hinted, full;
  for (unsigned seed = 21; seed < 27; ++seed) {
    auto poses = randomPoses(rig.scene, seed);
    // the objects moved a little since the last frame (as after a push)
    PoseHints hints;
    for (const auto& p : poses) {
      ImagePose t = tableToImagePose(rig.cam.calib, p.pose);
      hints[p.id] = {t.x + 6, t.y - 4, t.theta + degToRad(5)};
    }
    cv::Mat img = renderFrame(rig.cam, rig.scene, poses, seed);
    auto t0 = std::chrono::steady_clock::now();
    auto dets = rig.rec.locate(img, hints);
    hinted.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    EXPECT_EQ(rig.rec.stats().fallbacks, 0);
    expectPosesRight(rig, poses, dets, "hinted seed " + std::to_string(seed));
    t0 = std::chrono::steady_clock::now();
    rig.rec.locate(img);
    full.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::printf("[vision] 4 models, 512 × 484: biased %.1f ms, full search %.1f ms (medians)\n", median(hinted), median(full));
  // the brief's budget is 15 ms on one idle core; the bound here leaves room for a loaded machine
  EXPECT_LT(median(hinted), 60.0);
}

TEST(HoughRecognizer, WrongHintFallsBackToTheFullSearch) {
  Rig rig;
  auto poses = randomPoses(rig.scene, 31);
  cv::Mat img = renderFrame(rig.cam, rig.scene, poses, 31);
  PoseHints hints{{"l-shape", {20, 20, 0}}};
  auto dets = rig.rec.locate(img, hints);
  EXPECT_EQ(rig.rec.stats().fallbacks, 1);
  expectPosesRight(rig, poses, dets, "wrong hint");
}

TEST(HoughRecognizer, ImageModelConventionCentreAndCounterClockwiseTheta) {
  for (cv::Size size : {cv::Size(101, 81), cv::Size(100, 80)}) {  // odd and even: centre ((w − 1)/2, (h − 1)/2)
  SCOPED_TRACE(std::to_string(size.width) + " × " + std::to_string(size.height));
  // a model image: an asymmetric dark shape, off-centre in its image
  cv::Mat model(size, CV_8U, cv::Scalar(210));
  std::vector<cv::Point> shape{{20, 20}, {80, 25}, {70, 40}, {35, 38}, {30, 65}, {18, 60}};
  cv::fillPoly(model, std::vector<std::vector<cv::Point>>{shape}, cv::Scalar(40), cv::LINE_AA);
  cv::GaussianBlur(model, model, cv::Size(0, 0), 0.7);
  Model m = buildModel(model, "hook");
  EXPECT_EQ(m.symmetry_order, 1);
  HoughRecognizer rec;
  rec.addModel(m);
  // the frame: the model image turned by +37° (counter-clockwise as displayed) about its centre,
  // pasted with that centre at (300.0, 200.0) of a 512 × 484 frame
  const double angle = 37.0;
  cv::Point2f c(0.5f * (model.cols - 1), 0.5f * (model.rows - 1));
  cv::Mat R = cv::getRotationMatrix2D(c, angle, 1.0);
  R.at<double>(0, 2) += 300.0 - c.x;
  R.at<double>(1, 2) += 200.0 - c.y;
  cv::Mat frame;
  cv::warpAffine(model, frame, R, cv::Size(512, 484), cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(210));
  cv::Mat noise(frame.size(), CV_16S);
  cv::randn(noise, 0, 8);
  frame.convertTo(frame, CV_16S);
  frame += noise;
  frame.convertTo(frame, CV_8U);
  auto dets = rec.locate(frame);
  ASSERT_EQ(dets.size(), 1u);
  EXPECT_NEAR(dets[0].pose.x, 300.0, 0.5);
  EXPECT_NEAR(dets[0].pose.y, 200.0, 0.5);
  EXPECT_NEAR(radToDeg(dets[0].pose.theta), angle, 0.5);
  EXPECT_FALSE(dets[0].ambiguous);
  }
}

// The 5 mm pixels of §5.4 (5 × 5 px blocks here): with the smoothing raised to about half a block
// and the threshold lowered for the weaker edges that leaves, all four parts are found.
TEST(HoughRecognizer, QuantizedFiveMillimetrePixelsStillLocate) {
  Rig rig;
  rig.cam.quantize_m = 0.005;
  rig.rec.params().features.smooth_sigma = 3.0;
  rig.rec.params().features.abs_threshold = 12;
  for (unsigned seed : {1u, 4u, 5u}) {
    auto poses = randomPoses(rig.scene, seed);
    auto dets = rig.rec.locate(renderFrame(rig.cam, rig.scene, poses, seed));
    EXPECT_EQ(dets.size(), 4u);
    for (const Detection& d : dets) {
      ImagePose t = rig.truthOf(poses, d.model);
      double period = d.symmetry_order > 1 ? kTwoPi / d.symmetry_order : kTwoPi;
      EXPECT_LE(std::hypot(d.pose.x - t.x, d.pose.y - t.y), 2.0) << d.model;  // 5 px blocks
      EXPECT_LE(radToDeg(angleErrMod(d.pose.theta, t.theta, period)), 3.0) << d.model;
    }
  }
}

TEST(HoughRecognizer, TablePosesThroughTheCalibration) {
  Rig rig;
  auto poses = randomPoses(rig.scene, 12);
  auto dets = rig.rec.locate(renderFrame(rig.cam, rig.scene, poses, 12));
  attachTablePoses(dets, rig.cam.calib);
  ASSERT_EQ(dets.size(), 4u);
  for (const Detection& d : dets) {
    ASSERT_TRUE(d.table.has_value());
    for (const auto& p : poses)
      if (p.id == d.model) {
        EXPECT_LE(std::hypot(d.table->x - p.pose.x, d.table->y - p.pose.y), 0.001) << d.model;
        double period = d.symmetry_order > 1 ? kTwoPi / d.symmetry_order : kTwoPi;
        EXPECT_LE(radToDeg(angleErrMod(d.table->theta, p.pose.theta, period)), 1.0) << d.model;
      }
  }
}

TEST(GuilRecognizer, PeerFindsAPartInASmallFrame) {
  // one part on a small frame keeps the peer (seconds per full frame) fast enough for a unit test
  Rig rig;
  Scene one = rig.scene;
  SyntheticCamera cam = rig.cam;
  cam.calib = syntheticCalibration(0.1, 0.1, 0.26, 0.26, 180, 180, 1000.0);
  Pose2 pose{0.18, 0.18, degToRad(50)};
  cv::Mat img = renderFrame(cam, one, {{"l-shape", pose}}, 3);
  GuilRecognizer g;
  for (const Model& m : rig.rec.models())
    if (m.name == "l-shape") g.addModel(m);
  auto dets = g.locate(img);
  ASSERT_EQ(dets.size(), 1u);
  ImagePose t = tableToImagePose(cam.calib, pose);
  EXPECT_LE(std::hypot(dets[0].pose.x - t.x, dets[0].pose.y - t.y), 2.5);
  EXPECT_LE(radToDeg(angleErrMod(dets[0].pose.theta, t.theta, kTwoPi)), 2.5);
}

TEST(PoseTracker, FollowsTurningPartsAndKeepsTheSquaresThetaContinuous) {
  Rig rig;
  PoseTracker tracker(rig.rec);
  auto poses = randomPoses(rig.scene, 41);
  double lastSquare = 0;
  bool first = true;
  for (int step = 0; step < 8; ++step) {
    // every part turns 14° and slides 3 mm per frame (the square passes 90°)
    for (auto& p : poses) {
      p.pose.theta += degToRad(14);
      p.pose.x += 0.003 * (p.pose.x < 0.2286 ? 1 : -1);
    }
    auto dets = tracker.update(renderFrame(rig.cam, rig.scene, poses, 100 + step));
    ASSERT_EQ(dets.size(), 4u) << "step " << step;
    if (step > 0) {
      EXPECT_EQ(rig.rec.stats().fallbacks, 0) << "step " << step;
    }
    for (const Detection& d : dets) {
      ImagePose t = rig.truthOf(poses, d.model);
      EXPECT_LE(std::hypot(d.pose.x - t.x, d.pose.y - t.y), 1.0) << d.model << " step " << step;
      if (d.model == "square") {
        if (!first) {
          EXPECT_NEAR(radToDeg(d.pose.theta - lastSquare), -14.0, 1.0) << "step " << step;
        }
        lastSquare = d.pose.theta;
        first = false;
      }
    }
  }
}

TEST(HoughRecognizer, NearlySymmetricPartIsReportedAmbiguous) {
  // a 1 × 4 in bar with a 3 mm notch at one corner: turned by 180° it matches itself but for the notch
  Polygon notched;
  for (Vec2 v : std::initializer_list<Vec2>{{0, 0}, {0.1016, 0}, {0.1016, 0.0224}, {0.0986, 0.0224}, {0.0986, 0.0254}, {0, 0.0254}})
    notched.outer.push_back(v);
  notched = centredOnCentroid(notched);
  Scene s;
  s.objects.push_back(object("notched", notched));
  SyntheticCamera cam = defaultSyntheticCamera(s.workspace);
  HoughRecognizer rec;
  rec.addModel(sceneModels(s, cam.calib)[0]);
  for (unsigned seed : {1u, 2u, 3u}) {
    Pose2 pose{0.2, 0.22, 0.7 * seed};
    auto dets = rec.locate(renderFrame(cam, s, {{"notched", pose}}, seed));
    ASSERT_EQ(dets.size(), 1u);
    EXPECT_TRUE(dets[0].ambiguous) << "seed " << seed;
    ImagePose t = tableToImagePose(cam.calib, pose);
    EXPECT_LE(std::hypot(dets[0].pose.x - t.x, dets[0].pose.y - t.y), 1.5);
    EXPECT_LE(radToDeg(angleErrMod(dets[0].pose.theta, t.theta, kPi)), 1.0) << "right modulo 180°";
  }
}

TEST(HoughRecognizer, DegenerateFramesGiveNoDetectionAndNoCrash) {
  Rig rig;
  std::vector<cv::Mat> frames{cv::Mat(1, 1, CV_8U, cv::Scalar(100)), cv::Mat(5, 7, CV_8U, cv::Scalar(0)),
                              cv::Mat(484, 512, CV_8U, cv::Scalar(0)), cv::Mat(484, 512, CV_8U, cv::Scalar(255))};
  cv::Mat noise(200, 240, CV_8U);  // texture everywhere: many points, no shape
  cv::randu(noise, 0, 256);
  frames.push_back(noise);
  cv::Mat colour(484, 512, CV_8UC3, cv::Scalar(200, 200, 200));
  frames.push_back(colour);
  for (const cv::Mat& f : frames) EXPECT_TRUE(rig.rec.locate(f).empty()) << f.cols << " × " << f.rows;
  // a colour frame of real parts is read as grey
  auto poses = randomPoses(rig.scene, 8);
  cv::Mat grey = renderFrame(rig.cam, rig.scene, poses, 8), bgr;
  cv::cvtColor(grey, bgr, cv::COLOR_GRAY2BGR);
  EXPECT_EQ(rig.rec.locate(bgr).size(), 4u);
}
