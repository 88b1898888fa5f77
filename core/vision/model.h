#pragma once
// Models of §5.3.2.1: from an image of one object (dark on bright), a table indexed by gradient
// angle of the offsets from each interesting point to the reference point, per pyramid level, with
// the histogram filter that drops table rows holding n ≤ 3 entries (noisy vertex normals).
// A model also keeps sub-pixel edge points for the final refinement, its rotational symmetry and
// an outline polygon for drawing.
#include "core/geom/polygon.h"
#include "core/vision/features.h"

#include <opencv2/core.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace lcnp {

struct ModelParams {
  FeatureParams features;
  int min_row_entries = 4;                      // keep a row only with n > 3 entries (thesis)
  std::vector<float> row_bin_deg{2.f, 3.f, 4.f};  // gradient-angle width of a table row, per level
  double symmetry_match = 0.85;                 // self-match fraction that counts as a symmetry
};

/// One pyramid level of a model's table.
struct ModelLevel {
  int scale = 1;
  float ref_x = 0, ref_y = 0;   // reference point in level pixels of the model image
  struct Row {
    float angle_deg;            // mean gradient angle of its entries
    int begin, end;             // entries [begin, end)
  };
  std::vector<Row> rows;
  std::vector<cv::Vec2f> offsets;  // reference point − interesting point, level pixels
  /// offsets rotated by a = 0…359° (rows-down sense) and rounded with the ½-pixel stencil centre:
  /// rot[(a · n + e) · 2 + {0, 1}]; a point at integer corner (x, y) votes at (x, y) + rot.
  std::vector<int16_t> rot;
  int points_before_filter = 0;
  float radius = 0;                // largest offset length
};

/// A sub-pixel edge point of the model relative to its reference point (full-resolution pixels),
/// with its unit normal pointing towards the brighter side.
struct ModelEdge {
  float qx, qy, nx, ny;
};

struct Model {
  std::string name;
  cv::Mat image;                 // CV_8U, as given (unpadded)
  float ref_x = 0, ref_y = 0;    // reference point in `image` pixels, θ = 0 there
  std::vector<ModelLevel> levels;
  std::vector<ModelEdge> edges;
  float radius = 0;              // largest edge distance from the reference point (pixels)
  /// Rotational symmetry: 1 none, k > 1 the shape repeats every 360/k degrees, 0 any rotation.
  int symmetry_order = 1;
  float sym_cx = 0, sym_cy = 0;  // centre of that symmetry relative to the reference point
  Loop outline;                  // object outline relative to the reference point (pixels, rows down)
};

/// Largest model image side (pixels): a model is one object as the camera sees it (tens to hundreds
/// of pixels); building one takes time and memory in proportion to its area.
constexpr int kMaxModelSide = 2048;

/// Builds a model from an image of one dark object on a bright background; the reference point is
/// the image centre ((w − 1)/2, (h − 1)/2). Throws InputError (naming `name`) when the image has
/// no usable edge.
Model buildModel(const cv::Mat& gray, const std::string& name, const ModelParams& p = {});

/// Renders an object-frame polygon (metres, reference point at the origin) into a model image with
/// the linear map `A` (metres → image pixels, rows down, mirror included) and builds it; the
/// reference point lands on the image centre. `object_level`/`background` as the camera sees them.
Model buildModelFromPolygon(const Polygon& objectFrame, const cv::Matx22d& A, const std::string& name,
                            const ModelParams& p = {}, double object_level = 50, double background = 200,
                            double blur_sigma = 0.8);

/// Rotates a point of the model frame (rows-down sense, radians).
inline void rotateRowsDown(float a, float x, float y, float& ox, float& oy) {
  float c = std::cos(a), s = std::sin(a);
  ox = c * x - s * y;
  oy = s * x + c * y;
}

} // namespace lcnp
