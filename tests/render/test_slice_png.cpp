// Slice pictures and PGM dumps: layout, colours where cells are occupied, row order, files.
#include "core/cspace/cspace.h"
#include "core/render/slice_png.h"
#include "core/scene/scene_io.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

using namespace lcnp;

namespace {

std::string tempDir(const std::string& name) {
  auto p = std::filesystem::temp_directory_path() / ("lcnp-render-" + std::to_string(::getpid()) + "-" + name);
  std::filesystem::remove_all(p);
  return p.string();
}

// A grid with a known pattern: the left half of slice 1 occupied, plus one cell at the top-left corner of slice 0.
OccupancyGrid pattern() {
  GridSpec s;
  s.nx = 40;
  s.ny = 30;
  s.nt = 4;
  s.workspace = {0, 0, 0.4, 0.3};
  OccupancyGrid g(s);
  for (int j = 0; j < s.ny; ++j)
    for (int i = 0; i < s.nx / 2; ++i) g.set({i, j, 1}, true);
  g.set({0, s.ny - 1, 0}, true);
  return g;
}

} // namespace

TEST(SliceLayout, CellCentresMapToTheirPixels) {
  GridSpec s;
  SliceLayout L = sliceLayout(s);
  EXPECT_GE(L.cell_px, 2);
  for (Cell c : {Cell{0, 0, 0}, Cell{127, 127, 0}, Cell{5, 90, 0}}) {
    Pose2 p = s.cellCentre(c);
    cv::Point2d q = L.toPixel({p.x, p.y});
    cv::Point r = L.cellCentrePixel(c.i, c.j);
    EXPECT_NEAR(q.x, r.x, 1.0);
    EXPECT_NEAR(q.y, r.y, 1.0);
  }
  // Row 0 of the picture is the highest y.
  EXPECT_LT(L.cellCentrePixel(0, 127).y, L.cellCentrePixel(0, 0).y);
  EXPECT_GE(L.width, L.left + L.cell_px * s.nx);
  EXPECT_GE(L.height, L.top + L.cell_px * s.ny);
}

TEST(RenderSlice, OccupiedCellsShowTheOccupiedColour) {
  OccupancyGrid g = pattern();
  SliceView v;
  v.grid = &g;
  v.k = 1;
  SliceColours c;
  cv::Mat img = renderSlice(v, c);
  SliceLayout L = sliceLayout(g.spec);
  ASSERT_EQ(img.cols, L.width);
  ASSERT_EQ(img.rows, L.height);
  for (int j = 0; j < g.spec.ny; ++j)
    for (int i = 0; i < g.spec.nx; ++i) {
      cv::Point p = L.cellCentrePixel(i, j);
      EXPECT_EQ(img.at<cv::Vec3b>(p), g.occupied({i, j, 1}) ? c.occupied : c.free_cell) << i << "," << j;
    }
  // Slice 0: only the top-left cell, drawn at the top-left of the plot.
  v.k = 0;
  img = renderSlice(v, c);
  EXPECT_EQ(img.at<cv::Vec3b>(L.cellCentrePixel(0, g.spec.ny - 1)), c.occupied);
  EXPECT_EQ(img.at<cv::Vec3b>(L.cellCentrePixel(0, 0)), c.free_cell);
  EXPECT_LT(L.cellCentrePixel(0, g.spec.ny - 1).y, L.top + L.cell_px);
}

TEST(RenderSlice, DrawsObstaclesAndTheBoundary) {
  OccupancyGrid g = pattern();
  SliceView v;
  v.grid = &g;
  v.k = 0;
  Polygon box;
  box.outer = {{0.25, 0.1}, {0.35, 0.1}, {0.35, 0.2}, {0.25, 0.2}};
  v.obstacles = {box};
  v.boundary = {{{0.05, 0.05}, {0.15, 0.05}}};
  SliceColours c;
  cv::Mat img = renderSlice(v, c);
  SliceLayout L = sliceLayout(g.spec);
  cv::Vec3b inside = img.at<cv::Vec3b>(cv::Point(L.toPixel({0.3, 0.15})));
  EXPECT_LT(int(inside[0]) + inside[1] + inside[2], 3 * 200);  // darkened by the obstacle fill
  cv::Vec3b onLine = img.at<cv::Vec3b>(cv::Point(L.toPixel({0.1, 0.05})));
  EXPECT_GT(int(onLine[2]), 150);  // red
  EXPECT_LT(int(onLine[0]), 120);
}

TEST(RenderSlice, RejectsABadSlice) {
  OccupancyGrid g = pattern();
  SliceView v;
  v.grid = &g;
  v.k = 4;
  EXPECT_THROW(renderSlice(v), std::invalid_argument);
}

TEST(SlicePgm, HeaderSizeAndRowOrder) {
  OccupancyGrid g = pattern();
  std::string pgm = slicePgm(g, 0);
  const std::string header = "P5\n40 30\n255\n";
  ASSERT_EQ(pgm.substr(0, header.size()), header);
  ASSERT_EQ(pgm.size(), header.size() + 40 * 30);
  // The top-left cell (i = 0, j = ny−1) is the first byte; the rest of slice 0 is free.
  EXPECT_EQ((unsigned char)pgm[header.size()], 255);
  EXPECT_EQ((unsigned char)pgm[header.size() + 29 * 40], 0);
  std::string pgm1 = slicePgm(g, 1);
  EXPECT_EQ((unsigned char)pgm1[header.size() + 19], 255);
  EXPECT_EQ((unsigned char)pgm1[header.size() + 20], 0);
}

TEST(SlicePgm, WritesOneFilePerSliceIntoANewFolder) {
  OccupancyGrid g = pattern();
  std::string dir = tempDir("pgm") + "/nested";
  std::vector<std::string> files = writeSlicePgms(g, dir);
  ASSERT_EQ(files.size(), 4u);
  EXPECT_EQ(std::filesystem::path(files[0]).filename(), "slice_000.pgm");
  EXPECT_EQ(std::filesystem::path(files[3]).filename(), "slice_003.pgm");
  for (int k = 0; k < 4; ++k) {
    std::ifstream in(files[k], std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    EXPECT_EQ(ss.str(), slicePgm(g, k));
  }
  std::filesystem::remove_all(std::filesystem::path(dir).parent_path());
}

TEST(SlicePng, WritesAReadablePngOfARealBuild) {
  Scene s = loadScene(resolveScenePath("peg-in-hole"));
  const Object* peg = s.findObject(s.tasks[0].object);
  GridSpec spec;
  spec.workspace = s.workspace;
  spec.nx = spec.ny = 64;
  spec.nt = 12;
  std::vector<Polygon> obstacles = obstaclePolygons(s.obstacles);
  OccupancyGrid g = buildOccupancy(peg->polygon, obstacles, spec);
  SliceView v;
  v.grid = &g;
  v.k = 3;  // 90°
  v.obstacles = obstacles;
  v.object = peg->polygon;
  for (const Polygon& o : obstacles)
    for (const Segment& seg : cobstacleBoundary(peg->polygon, o, v.k * spec.dtheta())) v.boundary.push_back(seg);
  std::string dir = tempDir("png");
  std::filesystem::create_directories(dir);
  std::string file = dir + "/slice.png";
  writeSlicePng(v, file);
  cv::Mat img = cv::imread(file, cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  SliceLayout L = sliceLayout(spec);
  EXPECT_EQ(img.cols, L.width);
  EXPECT_EQ(img.rows, L.height);
  // Wherever the picture shows the occupied colour at a cell centre, the cell is occupied; and most
  // occupied cells away from the drawn obstacles show it.
  SliceColours c;
  int shown = 0, occupiedCells = 0;
  for (int j = 0; j < spec.ny; ++j)
    for (int i = 0; i < spec.nx; ++i) {
      bool isOcc = g.occupied({i, j, v.k});
      bool looks = img.at<cv::Vec3b>(L.cellCentrePixel(i, j)) == c.occupied;
      if (looks) {
        EXPECT_TRUE(isOcc) << i << "," << j;
      }
      occupiedCells += isOcc;
      shown += looks;
    }
  EXPECT_GT(occupiedCells, 0);
  EXPECT_GT(shown, occupiedCells / 4);
  std::filesystem::remove_all(dir);
}
