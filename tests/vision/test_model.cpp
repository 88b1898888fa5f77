#include "fixtures.h"
#include "core/util/error.h"

#include <gtest/gtest.h>

#include <set>

using namespace lcnp;
using namespace lcnp::testing;

static cv::Matx22d mirrorMm() { return {-1000.0, 0.0, 0.0, -1000.0}; }

TEST(Features, InterestingPointsAboveRelativeThresholdAndThinnedByStencil) {
  Scene s = partsScene();
  SyntheticCamera cam = defaultSyntheticCamera(s.workspace);
  cv::Mat img = renderFrame(cam, s, randomPoses(s, 4), 4);
  FeatureParams p;
  auto F = buildFeatures(img, p);
  ASSERT_EQ(F.size(), 3u);
  EXPECT_EQ(F[1].smooth.size(), cv::Size(256, 242));
  EXPECT_EQ(F[2].smooth.size(), cv::Size(128, 121));
  double sum = 0;
  for (int y = 0; y < F[0].gx.rows; ++y)
    for (int x = 0; x < F[0].gx.cols; ++x) sum += std::hypot(F[0].gx.at<float>(y, x), F[0].gy.at<float>(y, x));
  double mean = sum / F[0].gx.total();
  EXPECT_NEAR(F[0].threshold, std::max(1.75 * mean, 25.0), 1e-3);
  std::set<std::pair<int, int>> pts;
  for (const EdgePoint& e : F[0].points) {
    EXPECT_GT(e.mag, F[0].threshold);
    pts.insert({int(e.x), int(e.y)});
  }
  ASSERT_GT(pts.size(), 300u);
  for (auto [x, y] : pts) {
    EXPECT_FALSE(pts.count({x - 1, y}) || pts.count({x, y - 1}) || pts.count({x - 1, y - 1}))
        << "stencil neighbour of (" << x << ", " << y << ") also kept";
  }
  // no point away from the objects' edges (noise σ = 8 stays below the threshold)
  EXPECT_LT(F[0].points.size(), 2000u);
}

TEST(Model, TableRowsHoldMoreThanThreeEntries) {
  Scene s = partsScene();
  Model m = buildModelFromPolygon(s.objects[0].polygon, mirrorMm(), "l-shape");
  ASSERT_FALSE(m.levels.empty());
  for (const ModelLevel& L : m.levels) {
    ASSERT_FALSE(L.rows.empty());
    for (const auto& r : L.rows) EXPECT_GT(r.end - r.begin, 3);
    EXPECT_LT(int(L.offsets.size()), L.points_before_filter) << "vertex points filtered out";
    EXPECT_EQ(L.rot.size(), 360 * L.offsets.size() * 2);
  }
  // reference point at the image centre; the L's outline is its polygon at 1 px/mm
  EXPECT_FLOAT_EQ(m.ref_x, 0.5f * (m.image.cols - 1));
  EXPECT_EQ(m.outline.size(), 6u);
  EXPECT_NEAR(m.radius, 1000 * maxRadius(s.objects[0].polygon), 2.0);
}

TEST(Model, RotationalSymmetryOfTheParts) {
  Scene s = partsScene();
  std::map<std::string, int> expect{{"l-shape", 1}, {"triangle", 1}, {"square", 4}, {"bar", 2}};
  for (const Object& o : s.objects) EXPECT_EQ(buildModelFromPolygon(o.polygon, mirrorMm(), o.id).symmetry_order, expect[o.id]) << o.id;
  Polygon eq;
  for (int k = 0; k < 3; ++k) eq.outer.push_back(0.03 * Vec2{std::cos(k * kTwoPi / 3), std::sin(k * kTwoPi / 3)});
  EXPECT_EQ(buildModelFromPolygon(eq, mirrorMm(), "equilateral").symmetry_order, 3);
  Polygon disc;
  for (int k = 0; k < 64; ++k) disc.outer.push_back(0.025 * Vec2{std::cos(k * kTwoPi / 64), std::sin(k * kTwoPi / 64)});
  EXPECT_EQ(buildModelFromPolygon(disc, mirrorMm(), "disc").symmetry_order, 0);
}

TEST(Model, BadImagesAreInputErrors) {
  EXPECT_THROW(buildModel(cv::Mat(), "empty"), InputError);
  EXPECT_THROW(buildModel(cv::Mat(60, 60, CV_8U, cv::Scalar(200)), "blank"), InputError);
  EXPECT_THROW(buildModel(cv::Mat(4, 4, CV_8U, cv::Scalar(200)), "tiny"), InputError);
}
