#include "core/experiment/plot.h"

#include "core/util/files.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace lcnp {

namespace {

using Rgb = Rgb3;

// Tableau-like palette: distinct on white, readable in print.
const Rgb kPalette[] = {{31, 119, 180}, {255, 127, 14}, {44, 160, 44}, {214, 39, 40},
                        {148, 103, 189}, {140, 86, 75}, {227, 119, 194}, {127, 127, 127}};

Rgb colourOf(const PlotSeries& s, size_t i) { return s.rgb ? *s.rgb : kPalette[i % 8]; }

// Drawing primitives in pixel coordinates (y down); the SVG and the OpenCV canvas implement them.
struct Canvas {
  virtual ~Canvas() = default;
  virtual void line(double x0, double y0, double x1, double y1, Rgb c, double w, bool dashed = false) = 0;
  virtual void polyline(const std::vector<cv::Point2d>& pts, Rgb c, double w, bool closed, bool fill) = 0;
  virtual void rect(double x, double y, double w, double h, Rgb fill, std::optional<Rgb> stroke) = 0;
  virtual void circle(double x, double y, double r, Rgb c) = 0;
  // anchor: 0 left, 1 centre, 2 right; the baseline sits at y. vertical = rotated 90° counter-clockwise.
  virtual void text(double x, double y, const std::string& s, double size, int anchor, bool vertical = false,
                    bool bold = false) = 0;
  virtual double textWidth(const std::string& s, double size) const = 0;
};

std::string ascii(const std::string& s) {
  // Hershey fonts draw ASCII only: keep it, replace the rest (multi-byte UTF-8 becomes one '?').
  std::string o;
  for (size_t i = 0; i < s.size(); ++i) {
    unsigned char c = s[i];
    if (c < 0x80) o += char(c);
    else if ((c & 0xC0) == 0xC0) o += '?';
  }
  return o;
}

std::string xmlEscape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '&': o += "&amp;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

std::string hex(Rgb c) {
  char b[8];
  std::snprintf(b, sizeof b, "#%02x%02x%02x", c[0], c[1], c[2]);
  return b;
}

struct SvgCanvas : Canvas {
  std::ostringstream o;
  SvgCanvas(int w, int h) {
    o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w << "\" height=\"" << h << "\" viewBox=\"0 0 " << w
      << " " << h << "\" font-family=\"DejaVu Sans, Arial, sans-serif\">\n";
    o << "<rect x=\"0\" y=\"0\" width=\"" << w << "\" height=\"" << h << "\" fill=\"#ffffff\"/>\n";
  }
  void line(double x0, double y0, double x1, double y1, Rgb c, double w, bool dashed) override {
    o << "<line x1=\"" << x0 << "\" y1=\"" << y0 << "\" x2=\"" << x1 << "\" y2=\"" << y1 << "\" stroke=\"" << hex(c)
      << "\" stroke-width=\"" << w << "\"" << (dashed ? " stroke-dasharray=\"3,3\"" : "") << "/>\n";
  }
  void polyline(const std::vector<cv::Point2d>& pts, Rgb c, double w, bool closed, bool fill) override {
    o << "<" << (closed ? "polygon" : "polyline") << " points=\"";
    for (const auto& p : pts) o << p.x << "," << p.y << " ";
    o << "\" fill=\"" << (fill ? hex(c) : std::string("none")) << "\"" << (fill ? " fill-opacity=\"0.35\"" : "")
      << " stroke=\"" << hex(c) << "\" stroke-width=\"" << w << "\" stroke-linejoin=\"round\"/>\n";
  }
  void rect(double x, double y, double w, double h, Rgb fill, std::optional<Rgb> stroke) override {
    o << "<rect x=\"" << x << "\" y=\"" << y << "\" width=\"" << w << "\" height=\"" << h << "\" fill=\"" << hex(fill)
      << "\"";
    if (stroke) o << " stroke=\"" << hex(*stroke) << "\"";
    o << "/>\n";
  }
  void circle(double x, double y, double r, Rgb c) override {
    o << "<circle cx=\"" << x << "\" cy=\"" << y << "\" r=\"" << r << "\" fill=\"" << hex(c) << "\"/>\n";
  }
  void text(double x, double y, const std::string& s, double size, int anchor, bool vertical, bool bold) override {
    const char* a = anchor == 0 ? "start" : anchor == 1 ? "middle" : "end";
    o << "<text x=\"" << x << "\" y=\"" << y << "\" font-size=\"" << size << "\" text-anchor=\"" << a << "\"";
    if (bold) o << " font-weight=\"bold\"";
    if (vertical) o << " transform=\"rotate(-90 " << x << " " << y << ")\"";
    o << ">" << xmlEscape(s) << "</text>\n";
  }
  double textWidth(const std::string& s, double size) const override { return 0.55 * size * double(s.size()); }
  std::string finish() {
    o << "</svg>\n";
    return o.str();
  }
};

struct CvCanvas : Canvas {
  cv::Mat img;
  CvCanvas(int w, int h) : img(h, w, CV_8UC3, cv::Scalar(255, 255, 255)) {}
  static cv::Scalar bgr(Rgb c) { return cv::Scalar(c[2], c[1], c[0]); }
  static cv::Point P(double x, double y) { return cv::Point(int(std::lround(x)), int(std::lround(y))); }
  static double scaleOf(double size) { return size / 30.0; }  // FONT_HERSHEY_SIMPLEX is ~30 px tall at scale 1
  void line(double x0, double y0, double x1, double y1, Rgb c, double w, bool dashed) override {
    if (!dashed) {
      cv::line(img, P(x0, y0), P(x1, y1), bgr(c), std::max(1, int(std::lround(w))), cv::LINE_AA);
      return;
    }
    const double len = std::hypot(x1 - x0, y1 - y0);
    for (double t = 0; t < len; t += 6) {
      double t1 = std::min(len, t + 3);
      cv::line(img, P(x0 + (x1 - x0) * t / len, y0 + (y1 - y0) * t / len),
               P(x0 + (x1 - x0) * t1 / len, y0 + (y1 - y0) * t1 / len), bgr(c), 1, cv::LINE_AA);
    }
  }
  void polyline(const std::vector<cv::Point2d>& pts, Rgb c, double w, bool closed, bool fill) override {
    if (pts.empty()) return;
    std::vector<cv::Point> q;
    for (const auto& p : pts) q.push_back(P(p.x, p.y));
    if (fill && q.size() >= 3) {
      cv::Mat over = img.clone();
      cv::fillPoly(over, std::vector<std::vector<cv::Point>>{q}, bgr(c), cv::LINE_AA);
      cv::addWeighted(over, 0.35, img, 0.65, 0, img);
    }
    cv::polylines(img, std::vector<std::vector<cv::Point>>{q}, closed, bgr(c), std::max(1, int(std::lround(w))),
                  cv::LINE_AA);
  }
  void rect(double x, double y, double w, double h, Rgb fill, std::optional<Rgb> stroke) override {
    cv::rectangle(img, P(x, y), P(x + w, y + h), bgr(fill), cv::FILLED);
    if (stroke) cv::rectangle(img, P(x, y), P(x + w, y + h), bgr(*stroke), 1);
  }
  void circle(double x, double y, double r, Rgb c) override {
    cv::circle(img, P(x, y), std::max(1, int(std::lround(r))), bgr(c), cv::FILLED, cv::LINE_AA);
  }
  void text(double x, double y, const std::string& s0, double size, int anchor, bool vertical, bool bold) override {
    const std::string s = ascii(s0);
    const int th = bold ? 2 : 1;
    int base = 0;
    cv::Size sz = cv::getTextSize(s, cv::FONT_HERSHEY_SIMPLEX, scaleOf(size), th, &base);
    double off = anchor == 0 ? 0 : anchor == 1 ? sz.width / 2.0 : sz.width;
    if (!vertical) {
      cv::putText(img, s, P(x - off, y), cv::FONT_HERSHEY_SIMPLEX, scaleOf(size), cv::Scalar(30, 30, 30), th, cv::LINE_AA);
      return;
    }
    // Draw horizontally on a strip, then rotate it into place.
    cv::Mat strip(sz.height + base + 2, sz.width + 2, CV_8UC3, cv::Scalar(255, 255, 255));
    cv::putText(strip, s, cv::Point(1, sz.height), cv::FONT_HERSHEY_SIMPLEX, scaleOf(size), cv::Scalar(30, 30, 30), th,
                cv::LINE_AA);
    cv::Mat rot;
    cv::rotate(strip, rot, cv::ROTATE_90_COUNTERCLOCKWISE);
    int left = int(std::lround(x)) - sz.height;
    int top = int(std::lround(y - (sz.width - off)));
    cv::Rect dst(left, top, rot.cols, rot.rows);
    cv::Rect clip = dst & cv::Rect(0, 0, img.cols, img.rows);
    if (clip.area() <= 0) return;
    cv::Mat src = rot(cv::Rect(clip.x - dst.x, clip.y - dst.y, clip.width, clip.height));
    cv::Mat roi = img(clip);
    cv::min(roi, src, roi);  // dark text over the white background
  }
  double textWidth(const std::string& s, double size) const override {
    int base = 0;
    return cv::getTextSize(ascii(s), cv::FONT_HERSHEY_SIMPLEX, scaleOf(size), 1, &base).width;
  }
};

std::string tickLabel(double v, double step) {
  if (std::abs(v) < step * 1e-6) v = 0;
  int decimals = std::max(0, int(std::ceil(-std::log10(step) - 1e-9)));
  if (std::abs(v) >= 1e5) decimals = 0;
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", std::min(decimals, 6), v);
  return b;
}

bool isBars(const PlotSeries& s) { return s.style == SeriesStyle::Bars; }

void render(const Plot& p, Canvas& c) {
  const double W = p.width, H = p.height;
  const bool bars = std::any_of(p.series.begin(), p.series.end(), isBars);
  // Data range.
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const PlotSeries& s : p.series) {
    for (size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      x0 = std::min(x0, s.x[i]);
      x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, s.y[i]);
      y1 = std::max(y1, s.y[i]);
    }
  }
  if (!std::isfinite(x0)) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  if (bars) {
    x0 = -0.5;
    x1 = std::max(x1, double(p.categories.size()) - 1) + 0.5;
    y0 = std::min(0.0, y0);
    y1 = std::max(0.0, y1);
  }
  if (p.x_range) x0 = (*p.x_range)[0], x1 = (*p.x_range)[1];
  if (p.y_range) y0 = (*p.y_range)[0], y1 = (*p.y_range)[1];
  if (x1 - x0 < 1e-12) x0 -= 0.5, x1 += 0.5;
  if (y1 - y0 < 1e-12) y0 -= 0.5, y1 += 0.5;
  if (!p.y_range) {  // a little headroom, none below a zero baseline
    double m = 0.06 * (y1 - y0);
    y1 += m;
    if (!(bars && y0 == 0) && y0 != 0) y0 -= m;
  }
  if (!p.x_range && !bars) {
    double m = 0.03 * (x1 - x0);
    x0 -= m, x1 += m;
  }
  // Plot area.
  std::vector<size_t> named;
  for (size_t i = 0; i < p.series.size(); ++i)
    if (!p.series[i].name.empty()) named.push_back(i);
  double legend_w = 0;
  for (size_t i : named) legend_w = std::max(legend_w, c.textWidth(p.series[i].name, 11));
  legend_w += 40;
  // Maps (equal aspect) keep the legend outside the axes, so it hides no part of the scene.
  const bool legend_outside = p.equal_aspect && !named.empty();
  double left = 70, right = W - 20 - (legend_outside ? legend_w + 10 : 0), top = p.title.empty() ? 20 : 44,
         bottom = H - (p.x_label.empty() ? 40 : 58);
  if (p.equal_aspect) {
    double sx = (right - left) / (x1 - x0), sy = (bottom - top) / (y1 - y0);
    if (sx > sy) {
      double cx = 0.5 * (x0 + x1), half = 0.5 * (right - left) / sy;
      x0 = cx - half, x1 = cx + half;
    } else {
      double cy = 0.5 * (y0 + y1), half = 0.5 * (bottom - top) / sx;
      y0 = cy - half, y1 = cy + half;
    }
  }
  auto X = [&](double x) { return left + (x - x0) / (x1 - x0) * (right - left); };
  auto Y = [&](double y) { return bottom - (y - y0) / (y1 - y0) * (bottom - top); };
  const Rgb grid{225, 225, 225}, axis{60, 60, 60};

  // Grid and ticks.
  std::vector<double> yt = niceTicks(y0, y1), xt;
  if (bars) {
    for (size_t i = 0; i < p.categories.size(); ++i) xt.push_back(double(i));
  } else {
    xt = niceTicks(x0, x1);
  }
  const double ystep = yt.size() > 1 ? yt[1] - yt[0] : 1, xstep = xt.size() > 1 ? xt[1] - xt[0] : 1;
  for (double v : yt) {
    c.line(left, Y(v), right, Y(v), grid, 1);
    c.text(left - 6, Y(v) + 4, tickLabel(v, ystep), 11, 2);
  }
  for (double v : xt) {
    if (!bars) c.line(X(v), top, X(v), bottom, grid, 1);
    c.line(X(v), bottom, X(v), bottom + 4, axis, 1);
    std::string lab = bars ? (size_t(v) < p.categories.size() ? p.categories[size_t(v)] : "") : tickLabel(v, xstep);
    c.text(X(v), bottom + 17, lab, bars && p.categories.size() > 6 ? 9 : 11, 1);
  }
  c.line(left, bottom, right, bottom, axis, 1);
  c.line(left, top, left, bottom, axis, 1);
  if (!p.title.empty()) c.text(W / 2, 26, p.title, 15, 1, false, true);
  if (!p.x_label.empty()) c.text((left + right) / 2, H - 14, p.x_label, 12, 1);
  if (!p.y_label.empty()) c.text(18, (top + bottom) / 2, p.y_label, 12, 1, true);

  // Series.
  const int nbars = int(std::count_if(p.series.begin(), p.series.end(), isBars));
  int bar_index = 0;
  for (size_t si = 0; si < p.series.size(); ++si) {
    const PlotSeries& s = p.series[si];
    const Rgb col = colourOf(s, si);
    const size_t n = std::min(s.x.size(), s.y.size());
    if (s.style == SeriesStyle::Bars) {
      const double group = 0.8, bw = group / std::max(1, nbars);
      for (size_t i = 0; i < n; ++i) {
        double xa = s.x[i] - group / 2 + bw * bar_index, ya = std::max(0.0, s.y[i]), yb = std::min(0.0, s.y[i]);
        c.rect(X(xa), Y(ya), X(xa + bw) - X(xa), Y(yb) - Y(ya), col, Rgb{255, 255, 255});
      }
      ++bar_index;
      continue;
    }
    std::vector<cv::Point2d> pts;
    for (size_t i = 0; i < n; ++i)
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) pts.emplace_back(X(s.x[i]), Y(s.y[i]));
    if (s.style == SeriesStyle::Polygon) c.polyline(pts, col, 1.5, true, true);
    if (s.style == SeriesStyle::Line || s.style == SeriesStyle::LineMarkers) c.polyline(pts, col, 2, false, false);
    if (s.style == SeriesStyle::Markers || s.style == SeriesStyle::LineMarkers)
      for (const auto& q : pts) c.circle(q.x, q.y, 3.5, col);
  }

  // Legend (top right, inside the axes).
  if (!named.empty()) {
    const double bw = legend_w, bh = 18.0 * double(named.size()) + 8, by = top + 8;
    const double bx = legend_outside ? right + 10 : right - bw - 8;
    c.rect(bx, by, bw, bh, Rgb{255, 255, 255}, Rgb{190, 190, 190});
    for (size_t k = 0; k < named.size(); ++k) {
      const PlotSeries& s = p.series[named[k]];
      const Rgb col = colourOf(s, named[k]);
      double yy = by + 16 + 18.0 * double(k);
      if (s.style == SeriesStyle::Bars || s.style == SeriesStyle::Polygon) c.rect(bx + 8, yy - 9, 18, 10, col, std::nullopt);
      else c.line(bx + 6, yy - 4, bx + 28, yy - 4, col, 2);
      c.text(bx + 34, yy, s.name, 11, 0);
    }
  }
}

} // namespace

std::vector<double> niceTicks(double lo, double hi, int target) {
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return {lo};
  const double raw = (hi - lo) / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  std::vector<double> t;
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + step * 1e-9; v += step) t.push_back(v);
  return t;
}

std::string plotSvg(const Plot& p) {
  SvgCanvas c(p.width, p.height);
  render(p, c);
  return c.finish();
}

cv::Mat plotImage(const Plot& p) {
  CvCanvas c(p.width, p.height);
  render(p, c);
  return c.img;
}

std::vector<std::string> writePlot(const Plot& p, const std::string& base) {
  std::vector<uchar> png;
  if (!cv::imencode(".png", plotImage(p), png)) throw std::runtime_error("cannot encode " + base + ".png");
  writeFileAtomic(base + ".svg", plotSvg(p));
  writeFileAtomic(base + ".png", std::string(png.begin(), png.end()));
  return {base + ".svg", base + ".png"};
}

} // namespace lcnp
