// `lcnp puma` and `lcnp locate` run as real processes: known values, round trips through the
// printed JSON, and exit code 2 on bad input.
#include "tests/cli/cli_run.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <filesystem>
#include <vector>

using nlohmann::json;

TEST(CliPuma, ForwardKinematicsAtZeroMatchesCorkesPublishedPose) {
  // Corke, Robotics, Vision and Control §7.2: fkine(qz) for the Puma 560 = translation (0.4521, -0.1500, 0.4318), identity rotation.
  Result r = runLcnp("puma fk 0 0 0 0 0 0 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  json j = json::parse(r.out);
  EXPECT_NEAR(j["position"][0].get<double>(), 0.4521, 1e-4);
  EXPECT_NEAR(j["position"][1].get<double>(), -0.15005, 1e-4);
  EXPECT_NEAR(j["position"][2].get<double>(), 0.4318, 1e-4);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) EXPECT_NEAR(j["rotation"][a][b].get<double>(), a == b ? 1.0 : 0.0, 1e-12);
}

TEST(CliPuma, EveryPrintedIkSolutionReachesThePoseThroughFk) {
  Result r = runLcnp("puma ik 0.45 0.12 0.05 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  json j = json::parse(r.out);
  ASSERT_GE(j["solutions"].size(), 1u);
  for (const json& s : j["solutions"]) {
    std::string args = "puma fk";
    for (const json& q : s["joints_rad"]) args += " " + std::to_string(q.get<double>());
    Result f = runLcnp(args + " --json");
    ASSERT_EQ(f.code, 0) << f.err;
    json p = json::parse(f.out)["position"];
    EXPECT_NEAR(p[0].get<double>(), 0.45, 1e-5);
    EXPECT_NEAR(p[1].get<double>(), 0.12, 1e-5);
    EXPECT_NEAR(p[2].get<double>(), 0.05, 1e-5);
  }
}

TEST(CliPuma, BadArgumentsExitTwo) {
  EXPECT_EQ(runLcnp("puma fk 0 0 0").code, 2);
  EXPECT_EQ(runLcnp("puma fk 0 0 0 0 0 zero").code, 2);
  EXPECT_EQ(runLcnp("puma spin").code, 2);
}

namespace {

// An L outline in model-image pixels about the model's reference point (0, 0), y down.
std::vector<cv::Point2d> lOutline() {
  return {{-40, -30}, {50, -30}, {50, -5}, {-15, -5}, {-15, 60}, {-40, 60}};
}

void drawDark(cv::Mat& img, const std::vector<cv::Point2d>& pts) {
  // Supersampled anti-aliased fill (8 fractional bits).
  std::vector<cv::Point> p;
  for (auto q : pts) p.emplace_back(int(std::lround(q.x * 256)), int(std::lround(q.y * 256)));
  cv::fillPoly(img, std::vector<std::vector<cv::Point>>{p}, cv::Scalar(40), cv::LINE_AA, 8);
}

} // namespace

TEST(CliLocate, FindsAnImageModelAtItsRotatedPose) {
  namespace fs = std::filesystem;
  const std::string dir = scratch() + "/locate";
  fs::create_directories(dir + "/models");
  // The model image: its reference point is the image centre ((w-1)/2, (h-1)/2), θ = 0.
  cv::Mat model(161, 161, CV_8U, cv::Scalar(230));
  std::vector<cv::Point2d> m;
  for (auto q : lOutline()) m.push_back({q.x + 80, q.y + 80});
  drawDark(model, m);
  ASSERT_TRUE(cv::imwrite(dir + "/models/ell.png", model));
  // The frame: the same L turned 30° counter-clockwise as displayed, reference point at (300.0, 210.0).
  const double a = 30.0 * M_PI / 180.0, cx = 300, cy = 210;
  cv::Mat frame(484, 512, CV_8U, cv::Scalar(230));
  std::vector<cv::Point2d> f;
  for (auto q : lOutline()) f.push_back({cx + q.x * std::cos(a) + q.y * std::sin(a), cy - q.x * std::sin(a) + q.y * std::cos(a)});
  drawDark(frame, f);
  cv::Mat noise(frame.size(), CV_16S);
  cv::randn(noise, 0, 8);
  cv::Mat noisy;
  frame.convertTo(noisy, CV_16S);
  noisy += noise;
  noisy.convertTo(frame, CV_8U);
  ASSERT_TRUE(cv::imwrite(dir + "/frame.png", frame));

  Result r = runLcnp("locate " + quote(dir + "/frame.png") + " --models " + quote(dir + "/models") + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  json j = json::parse(r.out);
  ASSERT_EQ(j["detections"].size(), 1u) << r.out;
  const json& d = j["detections"][0];
  EXPECT_EQ(d["model"], "ell");
  EXPECT_NEAR(d["x_px"].get<double>(), cx, 1.0);
  EXPECT_NEAR(d["y_px"].get<double>(), cy, 1.0);
  double dtheta = std::remainder(d["theta_deg"].get<double>() - 30.0, 360.0);
  EXPECT_NEAR(dtheta, 0.0, 1.0);
  EXPECT_FALSE(d["ambiguous"].get<bool>());
  EXPECT_TRUE(j.contains("wall_ms"));

  // An empty table gives an empty list, not an error.
  cv::Mat empty(484, 512, CV_8U, cv::Scalar(230));
  ASSERT_TRUE(cv::imwrite(dir + "/empty.png", empty));
  r = runLcnp("locate " + quote(dir + "/empty.png") + " --models " + quote(dir + "/models") + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["detections"].size(), 0u);
}

TEST(CliLocate, BadInputExitsTwo) {
  EXPECT_EQ(runLcnp("locate /no/such/frame.png --models /no/such/dir").code, 2);
  const std::string dir = scratch() + "/locate-bad";
  std::filesystem::create_directories(dir + "/empty-models");
  std::ofstream(dir + "/not-an-image.png") << "hello";
  Result r = runLcnp("locate " + quote(dir + "/not-an-image.png") + " --models " + quote(dir + "/empty-models"));
  EXPECT_EQ(r.code, 2);
  EXPECT_FALSE(r.err.empty());
}
