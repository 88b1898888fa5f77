#include "core/util/error.h"
#include "core/vision/calibration.h"
#include "core/vision/synthetic.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

using namespace lcnp;

static const Box2 kWs{0, 0, 0.4572, 0.4572};

TEST(Calibration, RoundTripTableImageTableBelowHalfMillimetre) {
  // the "true" camera: mirrored, turned 3°, a little perspective
  SyntheticCamera cam;
  cam.calib = syntheticCalibration(kWs.xmin, kWs.ymin, kWs.xmax, kWs.ymax, 512, 484, 1000.0, degToRad(3), 0.03);
  cam.noise_sigma = 8;
  std::vector<Vec2> marks;
  for (double x : {0.03, 0.2286, 0.42})
    for (double y : {0.03, 0.2286, 0.42}) marks.push_back({x, y});
  Scene empty;
  cv::Mat img = renderFrame(cam, empty, {}, 7, marks, 0.005);
  // a user clicks near each mark; the core snaps to the disc's centroid
  std::vector<Vec2> rough;
  for (size_t i = 0; i < marks.size(); ++i) rough.push_back(tableToImage(cam.calib, marks[i]) + Vec2{3.0 - i % 3, -2.0 + i % 2});
  std::vector<Vec2> snapped = refineMarks(img, rough, 9.0);
  std::vector<CalibrationPoint> pts;
  for (size_t i = 0; i < marks.size(); ++i) pts.push_back({marks[i], snapped[i]});
  Calibration fitted = fitCalibration(pts, 512, 484);
  EXPECT_LT(maxResidual(fitted), 0.0005);
  double worst = 0;
  for (double x = 0; x <= 0.4572; x += 0.02)
    for (double y = 0; y <= 0.4572; y += 0.02) {
      Vec2 t{x, y};
      worst = std::max(worst, norm(imageToTable(fitted, tableToImage(cam.calib, t)) - t));
      EXPECT_LT(norm(imageToTable(fitted, tableToImage(fitted, t)) - t), 1e-9);
    }
  EXPECT_LT(worst, 0.0005) << "table → image (true camera) → table (fitted) error";
}

TEST(Calibration, CameraUnderTheTableIsMirrored) {
  Calibration c = syntheticCalibration(0, 0, 0.4572, 0.4572, 512, 484, 1000.0);
  EXPECT_TRUE(isMirrored(c));
  // table +x goes to the left of the image, table +y up the image
  Vec2 o = tableToImage(c, {0.2, 0.2}), ex = tableToImage(c, {0.21, 0.2}), ey = tableToImage(c, {0.2, 0.21});
  EXPECT_LT(ex.x, o.x - 9);
  EXPECT_LT(ey.y, o.y - 9);
  // so a counter-clockwise turn on the table is clockwise as the image is displayed
  ImagePose ip = tableToImagePose(c, {0.2, 0.2, degToRad(30)});
  EXPECT_NEAR(radToDeg(ip.theta), -30.0, 1e-6);
  Pose2 back = imageToTablePose(c, ip);
  EXPECT_NEAR(back.x, 0.2, 1e-9);
  EXPECT_NEAR(back.y, 0.2, 1e-9);
  EXPECT_NEAR(radToDeg(back.theta), 30.0, 1e-6);
  // a top view is not mirrored: build one from marks
  std::vector<CalibrationPoint> top{{{0, 0}, {10, 400}}, {{0.4, 0}, {410, 400}}, {{0.4, 0.4}, {410, 0}}, {{0, 0.4}, {10, 0}}};
  Calibration t = fitCalibration(top, 512, 484);
  EXPECT_FALSE(isMirrored(t));
  EXPECT_NEAR(radToDeg(tableToImagePose(t, {0.2, 0.2, degToRad(30)}).theta), 30.0, 1e-6);
}

TEST(Calibration, JsonRoundTrip) {
  Calibration c = syntheticCalibration(0, 0, 0.4572, 0.4572, 640, 480, 900.0, 0.1, 0.02);
  Calibration d = parseCalibration(calibrationToJson(c));
  EXPECT_EQ(d.width, 640);
  EXPECT_EQ(d.height, 480);
  EXPECT_EQ(d.points.size(), c.points.size());
  for (double x : {0.0, 0.2, 0.45})
    for (double y : {0.0, 0.3})
      EXPECT_LT(norm(tableToImage(d, {x, y}) - tableToImage(c, {x, y})), 1e-6);
  // from points alone
  nlohmann::json j = nlohmann::json::parse(calibrationToJson(c));
  j.erase("homography");
  Calibration e = parseCalibration(j.dump());
  EXPECT_LT(norm(tableToImage(e, {0.1, 0.1}) - tableToImage(c, {0.1, 0.1})), 1e-6);
}

static std::string pathOf(const std::string& json) {
  try {
    parseCalibration(json);
  } catch (const InputError& e) {
    return e.json_path;
  }
  return "(accepted)";
}

TEST(Calibration, BadJsonNamesThePath) {
  EXPECT_EQ(pathOf(R"({"points": [{"table": [0, 0], "image": [1, 1]}]})"), "/camera/points");
  EXPECT_EQ(pathOf(R"({"points": [{"table": [0, 0], "image": [0, 0]}, {"table": [1, 1], "image": [1, 1]},
                                  {"table": [2, 2], "image": [2, 2]}, {"table": [3, 3], "image": [3, 3]}]})"),
            "/camera/points");  // collinear
  EXPECT_EQ(pathOf(R"({"homography": [[1, 0, 0], [0, "x", 0], [0, 0, 1]]})"), "/camera/homography/1/1");
  EXPECT_EQ(pathOf(R"({"homography": [[0, 0, 0], [0, 0, 0], [0, 0, 1]]})"), "/camera/homography");
  EXPECT_EQ(pathOf(R"({"image_size": [0, 10], "homography": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]})"), "/camera/image_size");
  EXPECT_EQ(pathOf(R"({"lens": 3})"), "/camera/lens");
  EXPECT_EQ(pathOf(R"({})"), "/camera");
  EXPECT_EQ(pathOf(R"([1, 2)"), "/camera");
}
