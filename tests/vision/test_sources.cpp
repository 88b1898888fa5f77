#include "fixtures.h"
#include "core/util/error.h"
#include "core/util/files.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <filesystem>

using namespace lcnp;
using namespace lcnp::testing;

TEST(SyntheticSource, FramesCarryTruthAndFreshNoise) {
  Scene s = partsScene();
  auto poses = randomPoses(s, 3);
  SyntheticSource src(s, defaultSyntheticCamera(s.workspace), poses, 5);
  Frame a, b;
  ASSERT_TRUE(src.next(a));
  ASSERT_TRUE(src.next(b));
  EXPECT_EQ(a.image.size(), cv::Size(512, 484));
  EXPECT_EQ(a.image.type(), CV_8U);
  EXPECT_EQ(b.index, 1);
  EXPECT_GT(b.timestamp, a.timestamp);
  ASSERT_TRUE(a.truth.has_value());
  ASSERT_EQ(a.truth->objects.size(), 4u);
  EXPECT_EQ(a.truth->objects[2].id, poses[2].id);
  EXPECT_DOUBLE_EQ(a.truth->objects[2].pose.theta, poses[2].pose.theta);
  EXPECT_GT(cv::norm(a.image, b.image, cv::NORM_L1), 0.0) << "each frame gets its own noise";
  // moving an object shows in the next frame and in its truth
  auto moved = poses;
  moved[0].pose.x += 0.01;
  src.setPoses(moved);
  Frame c;
  src.next(c);
  EXPECT_DOUBLE_EQ(c.truth->objects[0].pose.x, moved[0].pose.x);
}

TEST(SyntheticCamera, ObjectsDarkTableBrightEdgesAntiAliasedAndUnbiased) {
  Scene s = partsScene();
  SyntheticCamera cam = defaultSyntheticCamera(s.workspace);
  cam.noise_sigma = 0;
  cam.blur_sigma = 0;
  Pose2 pose{0.2, 0.25, 0.4};
  cv::Mat img = renderFrame(cam, s, {{"square", pose}}, 1);
  Vec2 c = tableToImage(cam.calib, {pose.x, pose.y});
  EXPECT_NEAR(img.at<uint8_t>(int(c.y), int(c.x)), cam.object_level, 1);
  EXPECT_NEAR(img.at<uint8_t>(5, 5), cam.table_level, 1);
  // darkness-weighted centroid of the render = the projected centroid (no half-pixel shift)
  double sw = 0, sx = 0, sy = 0;
  int grey = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      double w = (cam.table_level - img.at<uint8_t>(y, x)) / (cam.table_level - cam.object_level);
      sw += w; sx += w * x; sy += w * y;
      int v = img.at<uint8_t>(y, x);
      grey += v > cam.object_level + 5 && v < cam.table_level - 5;
    }
  EXPECT_NEAR(sx / sw, c.x, 0.05);
  EXPECT_NEAR(sy / sw, c.y, 0.05);
  EXPECT_GT(grey, 100) << "edges are anti-aliased";
  // area: 2 in square at 1 px/mm
  EXPECT_NEAR(sw, 50.8 * 50.8, 30);
}

TEST(SyntheticCamera, FiveMillimetreQuantizationMakesBlocks) {
  Scene s = partsScene();
  SyntheticCamera cam = defaultSyntheticCamera(s.workspace);
  cam.noise_sigma = 0;
  cam.quantize_m = 0.005;
  cv::Mat img = renderFrame(cam, s, randomPoses(s, 2), 1);
  // 1 px per mm → 5 × 5 blocks: along a row, values change only at block boundaries
  int changes = 0, interior = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 1; x < img.cols; ++x)
      if (img.at<uint8_t>(y, x) != img.at<uint8_t>(y, x - 1)) {
        ++changes;
        interior += ((x * 102) / 512) == (((x - 1) * 102) / 512);  // both in the same block of the 102-wide grid
      }
  EXPECT_GT(changes, 50);
  EXPECT_EQ(interior, 0);
}

TEST(FolderSource, ReadsImagesInNameOrderAndRejectsBadInput) {
  namespace fs = std::filesystem;
  fs::path dir = fs::path(LCNP_BINARY_DIR) / "vision-folder-test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  cv::imwrite((dir / "b.png").string(), cv::Mat(10, 12, CV_8U, cv::Scalar(20)));
  cv::imwrite((dir / "a.png").string(), cv::Mat(10, 12, CV_8UC3, cv::Scalar(200, 200, 200)));
  writeFileAtomic((dir / "notes.txt").string(), "not an image");
  FolderSource src(dir.string());
  Frame f;
  ASSERT_TRUE(src.next(f));
  EXPECT_EQ(f.image.type(), CV_8U) << "colour frames become grey";
  EXPECT_EQ(f.image.at<uint8_t>(0, 0), 200);
  ASSERT_TRUE(src.next(f));
  EXPECT_EQ(f.image.at<uint8_t>(0, 0), 20);
  EXPECT_FALSE(src.next(f));
  EXPECT_THROW(FolderSource((dir / "missing").string()), InputError);
  fs::create_directories(dir / "empty");
  EXPECT_THROW(FolderSource((dir / "empty").string()), InputError);
  writeFileAtomic((dir / "broken.png").string(), "not a png");
  EXPECT_THROW(readGrayImage((dir / "broken.png").string()), InputError);
  EXPECT_THROW(VideoSource((dir / "no-such-video.avi").string()), InputError);
  EXPECT_THROW(openFrameSource((dir / "no-such-video.avi").string()), InputError);
  auto opened = openFrameSource(dir.string());
  EXPECT_EQ(opened->describe(), dir.string());
  ASSERT_TRUE(opened->next(f));  // the folder source, first image again
}

TEST(VideoSource, ReadsTheFramesOfAVideoFile) {
  namespace fs = std::filesystem;
  fs::path file = fs::path(LCNP_BINARY_DIR) / "vision-video-test.avi";
  {
    cv::VideoWriter w(file.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10.0, cv::Size(64, 48), true);
    if (!w.isOpened()) GTEST_SKIP() << "no video writer in this OpenCV build";
    for (int i = 0; i < 3; ++i) w.write(cv::Mat(48, 64, CV_8UC3, cv::Scalar(40 + 80 * i, 40 + 80 * i, 40 + 80 * i)));
  }
  VideoSource src(file.string());
  Frame f;
  int n = 0;
  double lastLevel = -1, lastT = -1;
  while (src.next(f)) {
    EXPECT_EQ(f.image.type(), CV_8U);
    EXPECT_EQ(f.index, n);
    EXPECT_FALSE(f.truth.has_value());
    double level = cv::mean(f.image)[0];
    EXPECT_GT(level, lastLevel + 40);
    EXPECT_GE(f.timestamp, lastT);
    lastLevel = level;
    lastT = f.timestamp;
    ++n;
  }
  EXPECT_EQ(n, 3);
}
