#pragma once
// Pictures of one θ slice of the C-space, drawn with OpenCV: occupied cells, the exact C-obstacle
// boundary from the convolution, the obstacles in the table frame, axes in metres and a legend.
#include "core/cspace/grid.h"
#include "core/geom/trace.h"

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace lcnp {

/// Where the plot sits in the picture: cell (i, j) covers pixels [left + i·cell_px, +cell_px) in x and
/// [top + (ny−1−j)·cell_px, +cell_px) in y (row 0 of the picture is the highest y).
struct SliceLayout {
  Box2 workspace;
  int nx = 0, ny = 0;
  int cell_px = 1;
  int left = 0, top = 0;      // plot origin (pixel of (xmin, ymax))
  int width = 0, height = 0;  // whole picture
  cv::Point2d toPixel(Vec2 p) const;
  /// Pixel at the centre of cell (i, j).
  cv::Point cellCentrePixel(int i, int j) const;
};
/// The layout for a grid: cells of at least 2 px, the plot about `plot_px` on its longer side.
SliceLayout sliceLayout(const GridSpec& spec, int plot_px = 768);

/// Colours (BGR) used by renderSlice, so tests and other views can match them.
struct SliceColours {
  cv::Vec3b background{255, 255, 255};
  cv::Vec3b free_cell{250, 247, 244};
  cv::Vec3b occupied{190, 140, 60};     // steel blue
  cv::Vec3b obstacle{55, 55, 55};
  cv::Vec3b boundary{40, 40, 220};      // red
  cv::Vec3b object{40, 150, 40};        // green
};

/// What to draw for slice k.
struct SliceView {
  const OccupancyGrid* grid = nullptr;
  int k = 0;
  std::vector<Polygon> obstacles;   // table frame
  std::vector<Segment> boundary;    // exact C-obstacle boundary at the slice angle (table frame)
  Polygon object;                   // object frame, reference point at the origin (legend inset)
  std::string title;                // e.g. "peg-in-hole: object peg"
};

/// Draws the slice (8-bit BGR).
cv::Mat renderSlice(const SliceView& view, const SliceColours& colours = {});
/// Renders and encodes a PNG. Throws std::runtime_error when OpenCV cannot encode it.
std::vector<uint8_t> slicePng(const SliceView& view);
/// Renders and writes a PNG (cv::imwrite). Throws std::runtime_error when it cannot write.
void writeSlicePng(const SliceView& view, const std::string& path);

/// Binary PGM (P5) of slice k: width nx, height ny, row 0 = highest y, 255 = occupied, 0 = free.
std::string slicePgm(const OccupancyGrid& grid, int k);
/// Writes slice_000.pgm … one per θ slice into dir (created when missing); returns the paths.
std::vector<std::string> writeSlicePgms(const OccupancyGrid& grid, const std::string& dir);

} // namespace lcnp
