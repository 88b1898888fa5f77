// The chart writer: ticks, and PNG/SVG files that show the series they were given.
#include "core/experiment/plot.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

using namespace lcnp;

namespace {
std::string tempDir(const std::string& name) {
  auto p = std::filesystem::temp_directory_path() / ("lcnp-exp-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p.string();
}
std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
size_t count(const std::string& s, const std::string& what) {
  size_t n = 0;
  for (size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}
// Pixels close to an RGB colour in a BGR image.
int pixelsNear(const cv::Mat& img, Rgb3 c) {
  int n = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      if (std::abs(p[2] - c[0]) < 12 && std::abs(p[1] - c[1]) < 12 && std::abs(p[0] - c[2]) < 12) ++n;
    }
  return n;
}
} // namespace

TEST(PlotTicks, NiceStepsCoverTheRange) {
  std::vector<double> t = niceTicks(0, 97);
  ASSERT_GE(t.size(), 4u);
  EXPECT_DOUBLE_EQ(t.front(), 0);
  EXPECT_GE(t.back(), 80);
  EXPECT_LE(t.back(), 97);
  const double step = t[1] - t[0];
  EXPECT_TRUE(step == 10 || step == 20 || step == 25) << step;
  for (size_t i = 1; i < t.size(); ++i) EXPECT_NEAR(t[i] - t[i - 1], step, 1e-9);
  std::vector<double> small = niceTicks(-0.013, 0.042);
  EXPECT_LE(small.front(), 0.0);
  EXPECT_GE(small.front(), -0.013 - 1e-12);
}

TEST(PlotWriter, LineChartPngAndSvgShowTheSeries) {
  Plot p;
  p.title = "Mean pushes vs k";
  p.x_label = "k";
  p.y_label = "pushes";
  PlotSeries a, b;
  a.name = "l = 1";
  a.x = {1, 2, 3, 4};
  a.y = {80, 60, 45, 40};
  a.style = SeriesStyle::LineMarkers;
  a.rgb = Rgb3{214, 39, 40};
  b.name = "l = 5";
  b.x = {1, 2, 3, 4};
  b.y = {50, 40, 35, 33};
  b.rgb = Rgb3{31, 119, 180};
  p.series = {a, b};
  const std::string dir = tempDir("line");
  std::vector<std::string> files = writePlot(p, dir + "/chart");
  ASSERT_EQ(files.size(), 2u);
  const std::string svg = slurp(dir + "/chart.svg");
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_NE(svg.find("l = 1"), std::string::npos);
  EXPECT_NE(svg.find("l = 5"), std::string::npos);
  EXPECT_NE(svg.find("Mean pushes vs k"), std::string::npos);
  EXPECT_EQ(count(svg, "<polyline"), 2u);  // one per series
  EXPECT_EQ(count(svg, "<circle"), 4u);    // markers of the LineMarkers series only
  cv::Mat img = cv::imread(dir + "/chart.png", cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, p.width);
  EXPECT_EQ(img.rows, p.height);
  EXPECT_GT(pixelsNear(img, *a.rgb), 100);  // both series are drawn
  EXPECT_GT(pixelsNear(img, *b.rgb), 100);
}

TEST(PlotWriter, GroupedBarsOnePerCategoryAndSeries) {
  Plot p;
  p.categories = {"gap", "clutter", "wall-slide"};
  PlotSeries a, b;
  a.name = "lcnp";
  b.name = "free_space";
  a.style = b.style = SeriesStyle::Bars;
  a.x = b.x = {0, 1, 2};
  a.y = {50, 60, 20};
  b.y = {80, 90, 25};
  p.series = {a, b};
  const std::string svg = plotSvg(p);
  // Background + legend box + 2 legend swatches + 6 bars.
  EXPECT_EQ(count(svg, "<rect"), 1u + 1u + 2u + 6u);
  for (const char* c : {"gap", "clutter", "wall-slide"}) EXPECT_NE(svg.find(c), std::string::npos);
  cv::Mat img = plotImage(p);
  // Taller bars are drawn with more pixels: the free_space series (orange) outweighs lcnp (blue).
  EXPECT_GT(pixelsNear(img, {255, 127, 14}), pixelsNear(img, {31, 119, 180}));
}

TEST(PlotWriter, EscapesTextInSvg) {
  Plot p;
  p.title = "a < b & c";
  PlotSeries s;
  s.x = {0, 1};
  s.y = {0, 1};
  p.series = {s};
  const std::string svg = plotSvg(p);
  EXPECT_NE(svg.find("a &lt; b &amp; c"), std::string::npos);
  EXPECT_EQ(svg.find("a < b"), std::string::npos);
}
