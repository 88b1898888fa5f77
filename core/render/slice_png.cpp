#include "core/render/slice_png.h"
#include "core/util/files.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <stdexcept>

namespace lcnp {

namespace {

constexpr int kMarginLeft = 78, kMarginTop = 56, kMarginBottom = 62, kLegendWidth = 270;
constexpr int kShift = 4;  // sub-pixel bits for cv drawing
constexpr double kSub = 1 << kShift;
const int kFont = cv::FONT_HERSHEY_SIMPLEX;

cv::Scalar sc(cv::Vec3b c) { return cv::Scalar(c[0], c[1], c[2]); }
cv::Point sub(cv::Point2d p) { return cv::Point(int(std::lround(p.x * kSub)), int(std::lround(p.y * kSub))); }

void text(cv::Mat& img, const std::string& s, cv::Point at, double scale = 0.45, cv::Scalar colour = {40, 40, 40},
          int thickness = 1) {
  cv::putText(img, s, at, kFont, scale, colour, thickness, cv::LINE_AA);
}
int textWidth(const std::string& s, double scale, int thickness = 1) {
  int base = 0;
  return cv::getTextSize(s, kFont, scale, thickness, &base).width;
}

// A tick step of 1, 2 or 5 × 10^n giving about `target` ticks over `span`.
double niceStep(double span, int target) {
  double raw = span / target, p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw) return m * p;
  return 10 * p;
}

std::vector<std::vector<cv::Point>> contours(const Polygon& poly, const std::function<cv::Point2d(Vec2)>& map) {
  std::vector<std::vector<cv::Point>> out;
  auto add = [&](const Loop& l) {
    std::vector<cv::Point> c;
    for (Vec2 v : l) c.push_back(sub(map(v)));
    out.push_back(c);
  };
  add(poly.outer);
  for (const Loop& h : poly.holes) add(h);
  return out;
}

std::string fmt(const char* f, double v) {
  char buf[64];
  if (std::abs(v) < 1e-12) v = 0;  // no "-0.0" labels
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

} // namespace

cv::Point2d SliceLayout::toPixel(Vec2 p) const {
  double sx = cell_px * nx / (workspace.xmax - workspace.xmin);
  double sy = cell_px * ny / (workspace.ymax - workspace.ymin);
  return {left + (p.x - workspace.xmin) * sx, top + (workspace.ymax - p.y) * sy};
}

cv::Point SliceLayout::cellCentrePixel(int i, int j) const {
  return {left + i * cell_px + cell_px / 2, top + (ny - 1 - j) * cell_px + cell_px / 2};
}

SliceLayout sliceLayout(const GridSpec& spec, int plot_px) {
  SliceLayout L;
  L.workspace = spec.workspace;
  L.nx = spec.nx;
  L.ny = spec.ny;
  L.cell_px = std::max(2, int(std::lround(double(plot_px) / std::max(spec.nx, spec.ny))));
  L.left = kMarginLeft;
  L.top = kMarginTop;
  L.width = kMarginLeft + L.cell_px * spec.nx + 24 + kLegendWidth;
  L.height = std::max(kMarginTop + L.cell_px * spec.ny + kMarginBottom, kMarginTop + 420);
  return L;
}

cv::Mat renderSlice(const SliceView& v, const SliceColours& c) {
  if (!v.grid) throw std::invalid_argument("renderSlice: no grid");
  const OccupancyGrid& g = *v.grid;
  const GridSpec& spec = g.spec;
  if (v.k < 0 || v.k >= spec.nt) throw std::invalid_argument("renderSlice: slice out of range");
  const SliceLayout L = sliceLayout(spec);
  cv::Mat img(L.height, L.width, CV_8UC3, sc(c.background));
  const int plotW = L.cell_px * spec.nx, plotH = L.cell_px * spec.ny;
  auto map = [&](Vec2 p) { return L.toPixel(p); };

  // Cells.
  const uint8_t* s = g.slice(v.k);
  size_t occupied = 0;
  for (int j = 0; j < spec.ny; ++j)
    for (int i = 0; i < spec.nx; ++i) {
      bool occ = s[size_t(j) * spec.nx + i] != 0;
      occupied += occ;
      cv::Rect r(L.left + i * L.cell_px, L.top + (spec.ny - 1 - j) * L.cell_px, L.cell_px, L.cell_px);
      img(r).setTo(sc(occ ? c.occupied : c.free_cell));
    }
  // Faint grid lines every 8 cells (blended, so they stay quiet over both colours), to count cells by.
  {
    cv::Mat layer = img.clone();
    for (int i = 8; i < spec.nx; i += 8)
      cv::line(layer, {L.left + i * L.cell_px, L.top}, {L.left + i * L.cell_px, L.top + plotH - 1}, {255, 255, 255}, 1);
    for (int j = 8; j < spec.ny; j += 8)
      cv::line(layer, {L.left, L.top + plotH - j * L.cell_px}, {L.left + plotW - 1, L.top + plotH - j * L.cell_px},
               {255, 255, 255}, 1);
    cv::Mat grey = layer.clone();
    for (int i = 8; i < spec.nx; i += 8)
      cv::line(grey, {L.left + i * L.cell_px, L.top}, {L.left + i * L.cell_px, L.top + plotH - 1}, {200, 200, 200}, 1);
    for (int j = 8; j < spec.ny; j += 8)
      cv::line(grey, {L.left, L.top + plotH - j * L.cell_px}, {L.left + plotW - 1, L.top + plotH - j * L.cell_px},
               {200, 200, 200}, 1);
    // White lines over occupied cells, light grey over free ones.
    for (int j = 0; j < spec.ny; ++j)
      for (int i = 0; i < spec.nx; ++i)
        if (!s[size_t(j) * spec.nx + i]) {
          cv::Rect r(L.left + i * L.cell_px, L.top + (spec.ny - 1 - j) * L.cell_px, L.cell_px, L.cell_px);
          grey(r).copyTo(layer(r));
        }
    cv::addWeighted(layer, 0.45, img, 0.55, 0, img);
  }
  // Obstacles: translucent fill with a dark outline, so the occupied cells around them show.
  {
    cv::Mat layer = img.clone();
    for (const Polygon& o : v.obstacles) cv::fillPoly(layer, contours(o, map), sc(c.obstacle), cv::LINE_AA, kShift);
    cv::addWeighted(layer, 0.55, img, 0.45, 0, img);
    for (const Polygon& o : v.obstacles) cv::polylines(img, contours(o, map), true, {20, 20, 20}, 1, cv::LINE_AA, kShift);
  }
  // The exact boundary of the C-obstacles (the convolution), clipped to the plot.
  {
    cv::Mat plot = img(cv::Rect(0, 0, L.left + plotW, L.top + plotH));
    for (const Segment& seg : v.boundary) {
      cv::Point a = sub(map(seg.a)), b = sub(map(seg.b));
      cv::line(plot, a, b, sc(c.boundary), 2, cv::LINE_AA, kShift);
    }
    // Repaint the margins the clipped lines may have crossed.
    img(cv::Rect(0, 0, L.left, L.top + plotH)).setTo(sc(c.background));
    img(cv::Rect(0, 0, L.left + plotW, L.top)).setTo(sc(c.background));
  }
  cv::rectangle(img, {L.left - 1, L.top - 1}, {L.left + plotW, L.top + plotH}, {30, 30, 30}, 1);

  // Axes in metres.
  const Box2& ws = spec.workspace;
  double stepX = niceStep(ws.xmax - ws.xmin, 8), stepY = niceStep(ws.ymax - ws.ymin, 8);
  int decX = std::max(0, int(-std::floor(std::log10(stepX) + 1e-9))), decY = std::max(0, int(-std::floor(std::log10(stepY) + 1e-9)));
  std::string fx = "%." + std::to_string(decX) + "f", fy = "%." + std::to_string(decY) + "f";
  for (double x = std::ceil(ws.xmin / stepX - 1e-9) * stepX; x <= ws.xmax + 1e-9; x += stepX) {
    int px = int(std::lround(map({x, ws.ymin}).x));
    cv::line(img, {px, L.top + plotH}, {px, L.top + plotH + 6}, {30, 30, 30}, 1);
    std::string t = fmt(fx.c_str(), x);
    text(img, t, {px - textWidth(t, 0.42) / 2, L.top + plotH + 22}, 0.42);
  }
  for (double y = std::ceil(ws.ymin / stepY - 1e-9) * stepY; y <= ws.ymax + 1e-9; y += stepY) {
    int py = int(std::lround(map({ws.xmin, y}).y));
    cv::line(img, {L.left - 7, py}, {L.left - 1, py}, {30, 30, 30}, 1);
    std::string t = fmt(fy.c_str(), y);
    text(img, t, {L.left - 11 - textWidth(t, 0.42), py + 5}, 0.42);
  }
  text(img, "x (m)", {L.left + plotW / 2 - 20, L.top + plotH + 46}, 0.5);
  {
    // The y label written sideways: draw on a strip and rotate it.
    std::string t = "y (m)";
    cv::Mat strip(24, textWidth(t, 0.5) + 8, CV_8UC3, sc(c.background));
    text(strip, t, {4, 17}, 0.5);
    cv::Mat rot;
    cv::rotate(strip, rot, cv::ROTATE_90_COUNTERCLOCKWISE);
    int y0 = L.top + plotH / 2 - rot.rows / 2;
    if (y0 >= 0 && y0 + rot.rows <= img.rows) rot.copyTo(img(cv::Rect(6, y0, rot.cols, rot.rows)));
  }

  // Title.
  const double thetaDeg = radToDeg(v.k * spec.dtheta());
  std::string title = v.title.empty() ? std::string("C-space slice") : v.title;
  text(img, title, {L.left, 24}, 0.6, {20, 20, 20}, 1);
  text(img, "slice k = " + std::to_string(v.k) + " of " + std::to_string(spec.nt) + ",  theta = " + fmt("%.1f", thetaDeg) +
                " deg",
       {L.left, 46}, 0.5, {70, 70, 70});

  // Legend.
  const int lx = L.left + plotW + 24;
  int ly = L.top + 8;
  auto swatch = [&](cv::Vec3b col, const std::string& label, bool line) {
    if (line) cv::line(img, {lx, ly - 5}, {lx + 26, ly - 5}, sc(col), 2, cv::LINE_AA);
    else {
      cv::rectangle(img, {lx, ly - 13}, {lx + 26, ly + 3}, sc(col), cv::FILLED);
      cv::rectangle(img, {lx, ly - 13}, {lx + 26, ly + 3}, {120, 120, 120}, 1);
    }
    text(img, label, {lx + 36, ly});
    ly += 26;
  };
  text(img, "Legend", {lx, ly}, 0.55, {20, 20, 20});
  ly += 28;
  swatch(c.occupied, "occupied cell", false);
  swatch(c.free_cell, "free cell", false);
  cv::Vec3b obsBlend;
  for (int ch = 0; ch < 3; ++ch) obsBlend[ch] = cv::saturate_cast<uint8_t>(0.55 * c.obstacle[ch] + 0.45 * c.occupied[ch]);
  swatch(obsBlend, "obstacle (table frame)", false);
  swatch(c.boundary, "exact C-obstacle boundary", true);
  ly += 6;
  const size_t cells = size_t(spec.nx) * spec.ny;
  text(img, "grid " + std::to_string(spec.nx) + " x " + std::to_string(spec.ny) + " x " + std::to_string(spec.nt), {lx, ly});
  ly += 20;
  text(img, "cell " + fmt("%.2f", spec.dx() * 1000) + " x " + fmt("%.2f", spec.dy() * 1000) + " mm, " +
                fmt("%.1f", radToDeg(spec.dtheta())) + " deg",
       {lx, ly});
  ly += 20;
  text(img, "occupied " + std::to_string(occupied) + " of " + std::to_string(cells) + " (" +
                fmt("%.1f", 100.0 * occupied / double(cells)) + "%)",
       {lx, ly});
  ly += 34;

  // The object at the slice angle, reference point marked, at the plot's scale when it fits.
  if (!v.object.outer.empty()) {
    text(img, "object at theta (to scale)", {lx, ly});
    ly += 12;
    const int box = kLegendWidth - 30;
    Polygon turned = transformed(v.object, Pose2{0, 0, v.k * spec.dtheta()});
    double r = std::max(maxRadius(turned), 1e-9);
    double pxPerM = L.cell_px * spec.nx / (ws.xmax - ws.xmin);
    bool toScale = 2 * r * pxPerM <= box - 16;
    if (!toScale) pxPerM = (box - 16) / (2 * r);
    cv::Point2d centre(lx + box / 2.0, ly + box / 2.0);
    auto omap = [&](Vec2 p) { return cv::Point2d(centre.x + p.x * pxPerM, centre.y - p.y * pxPerM); };
    cv::rectangle(img, {lx, ly}, {lx + box, ly + box}, {200, 200, 200}, 1);
    cv::fillPoly(img, contours(turned, omap), sc(c.object), cv::LINE_AA, kShift);
    cv::polylines(img, contours(turned, omap), true, {20, 90, 20}, 1, cv::LINE_AA, kShift);
    cv::drawMarker(img, centre, {255, 255, 255}, cv::MARKER_CROSS, 10, 2, cv::LINE_AA);
    cv::drawMarker(img, centre, {0, 0, 0}, cv::MARKER_CROSS, 10, 1, cv::LINE_AA);
    ly += box + 18;
    text(img, toScale ? "+ reference point (centroid)" : "+ reference point (enlarged)", {lx, ly}, 0.42, {90, 90, 90});
  }
  return img;
}

std::vector<uint8_t> slicePng(const SliceView& view) {
  std::vector<uchar> buf;
  if (!cv::imencode(".png", renderSlice(view), buf)) throw std::runtime_error("cannot encode the slice as PNG");
  return buf;
}

void writeSlicePng(const SliceView& view, const std::string& path) {
  const std::vector<uint8_t> buf = slicePng(view);
  writeFileAtomic(path, std::string(buf.begin(), buf.end()));
}

std::string slicePgm(const OccupancyGrid& grid, int k) {
  const GridSpec& s = grid.spec;
  std::string out = "P5\n" + std::to_string(s.nx) + " " + std::to_string(s.ny) + "\n255\n";
  const size_t header = out.size();
  out.resize(header + size_t(s.nx) * s.ny);
  const uint8_t* sl = grid.slice(k);
  for (int row = 0; row < s.ny; ++row) {
    int j = s.ny - 1 - row;  // row 0 is the highest y
    for (int i = 0; i < s.nx; ++i) out[header + size_t(row) * s.nx + i] = sl[size_t(j) * s.nx + i] ? char(255) : char(0);
  }
  return out;
}

std::vector<std::string> writeSlicePgms(const OccupancyGrid& grid, const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (!std::filesystem::is_directory(dir)) throw std::runtime_error(dir + ": cannot create directory: " + ec.message());
  std::vector<std::string> paths;
  for (int k = 0; k < grid.spec.nt; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "slice_%03d.pgm", k);
    std::string p = (std::filesystem::path(dir) / name).string();
    writeFileAtomic(p, slicePgm(grid, k));
    paths.push_back(p);
  }
  return paths;
}

} // namespace lcnp
