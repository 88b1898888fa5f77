#pragma once
// Small charts for the batch runs and the thesis experiments: line, marker, bar and polygon series
// on one pair of axes with ticks, a legend and a title, written as SVG text and as a PNG (OpenCV).
// Both outputs come from one layout, so they show the same thing.
#include <opencv2/core.hpp>

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace lcnp {

using Rgb3 = std::array<uint8_t, 3>;

enum class SeriesStyle { Line, LineMarkers, Markers, Bars, Polygon };

struct PlotSeries {
  std::string name;  // legend entry; empty = not in the legend
  std::vector<double> x, y;
  SeriesStyle style = SeriesStyle::Line;
  std::optional<Rgb3> rgb;  // default: the palette colour of the series index
};

struct Plot {
  std::string title, x_label, y_label;
  std::vector<PlotSeries> series;
  /// Bar charts: x of a Bars series is the category index 0..n-1, labelled with these names.
  std::vector<std::string> categories;
  bool equal_aspect = false;  // one unit in x is as long as one unit in y (traces on a table)
  int width = 720, height = 450;
  std::optional<std::array<double, 2>> x_range, y_range;  // else from the data (bars start at 0)
};

/// "Nice" tick values (1, 2, 5 × 10^n steps) covering [lo, hi], about `target` of them.
std::vector<double> niceTicks(double lo, double hi, int target = 6);

/// The plot as a standalone SVG document.
std::string plotSvg(const Plot& p);
/// The plot drawn into a BGR image of p.width × p.height.
cv::Mat plotImage(const Plot& p);
/// Writes base + ".svg" and base + ".png" (atomically); returns the two paths.
std::vector<std::string> writePlot(const Plot& p, const std::string& base);

} // namespace lcnp
