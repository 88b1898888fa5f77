#include "core/vision/calibration.h"
#include "core/scene/json_read.h"
#include "core/util/error.h"

#include <nlohmann/json.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>

namespace lcnp {

static Vec2 applyH(const cv::Matx33d& H, Vec2 p) {
  cv::Vec3d q = H * cv::Vec3d(p.x, p.y, 1.0);
  return {q[0] / q[2], q[1] / q[2]};
}

Calibration calibrationFromHomography(const cv::Matx33d& H, int width, int height) {
  double det = cv::determinant(H);
  if (!std::isfinite(det) || std::abs(det) < 1e-300)
    throw InputError("", "/camera/homography", "homography is singular");
  for (int i = 0; i < 9; ++i)
    if (!std::isfinite(H.val[i])) throw InputError("", "/camera/homography", "homography has a non-finite entry");
  if (width <= 0 || height <= 0) throw InputError("", "/camera/image_size", "image size must be positive");
  Calibration c;
  c.table_to_image = H * (1.0 / H(2, 2));
  c.image_to_table = H.inv();
  c.image_to_table = c.image_to_table * (1.0 / c.image_to_table(2, 2));
  c.width = width;
  c.height = height;
  c.valid = true;
  return c;
}

Calibration fitCalibration(const std::vector<CalibrationPoint>& pts, int width, int height) {
  if (pts.size() < 4)
    throw InputError("", "/camera/points", "a calibration needs at least 4 marked points, got " + std::to_string(pts.size()));
  std::vector<cv::Point2d> src, dst;
  for (const auto& p : pts) {
    if (!std::isfinite(p.table.x) || !std::isfinite(p.table.y) || !std::isfinite(p.image.x) || !std::isfinite(p.image.y))
      throw InputError("", "/camera/points", "a marked point has a non-finite coordinate");
    src.emplace_back(p.table.x, p.table.y);
    dst.emplace_back(p.image.x, p.image.y);
  }
  // Degenerate marks (three or more on a line among only four) give no usable homography.
  double area = 0;
  std::vector<cv::Point2f> hull, fsrc(src.begin(), src.end());
  cv::convexHull(fsrc, hull);
  if (hull.size() >= 3) area = cv::contourArea(hull);
  Box2 b{src[0].x, src[0].y, src[0].x, src[0].y};
  for (auto& s : src) b = {std::min(b.xmin, s.x), std::min(b.ymin, s.y), std::max(b.xmax, s.x), std::max(b.ymax, s.y)};
  double diag2 = (b.xmax - b.xmin) * (b.xmax - b.xmin) + (b.ymax - b.ymin) * (b.ymax - b.ymin);
  if (hull.size() < 3 || area < 1e-3 * diag2)
    throw InputError("", "/camera/points", "the marked points are (nearly) collinear");
  cv::Mat H = cv::findHomography(src, dst, 0);
  if (H.empty()) throw InputError("", "/camera/points", "no homography fits the marked points");
  Calibration c = calibrationFromHomography(cv::Matx33d(H), width, height);
  c.points = pts;
  return c;
}

Vec2 tableToImage(const Calibration& c, Vec2 p) { return applyH(c.table_to_image, p); }
Vec2 imageToTable(const Calibration& c, Vec2 p) { return applyH(c.image_to_table, p); }

cv::Matx22d tableToImageJacobian(const Calibration& c, Vec2 p) {
  const cv::Matx33d& H = c.table_to_image;
  double w = H(2, 0) * p.x + H(2, 1) * p.y + H(2, 2);
  Vec2 q = applyH(H, p);
  return {(H(0, 0) - q.x * H(2, 0)) / w, (H(0, 1) - q.x * H(2, 1)) / w,
          (H(1, 0) - q.y * H(2, 0)) / w, (H(1, 1) - q.y * H(2, 1)) / w};
}

bool isMirrored(const Calibration& c) {
  // Image rows grow downwards: a top view has a negative determinant (y flips), a view from below a positive one.
  Vec2 centre = imageToTable(c, {0.5 * (c.width - 1), 0.5 * (c.height - 1)});
  return cv::determinant(tableToImageJacobian(c, centre)) > 0;
}

double maxResidual(const Calibration& c) {
  double worst = 0;
  for (const auto& p : c.points) worst = std::max(worst, norm(imageToTable(c, p.image) - p.table));
  return worst;
}

static double angleOf(cv::Vec2d v) { return std::atan2(v[1], v[0]); }

ImagePose tableToImagePose(const Calibration& c, const Pose2& t) {
  Vec2 u = tableToImage(c, {t.x, t.y});
  cv::Matx22d J = tableToImageJacobian(c, {t.x, t.y});
  // rotation a (rows-down sense) that carries the table's x axis image onto the body's x axis image
  double a = angleOf(J * cv::Vec2d(std::cos(t.theta), std::sin(t.theta))) - angleOf(J * cv::Vec2d(1, 0));
  return {u.x, u.y, wrapPi(-a)};
}

Pose2 imageToTablePose(const Calibration& c, const ImagePose& p) {
  Vec2 t = imageToTable(c, {p.x, p.y});
  cv::Matx22d J = tableToImageJacobian(c, t);
  double a = -p.theta, ca = std::cos(a), sa = std::sin(a);
  cv::Vec2d ex = J * cv::Vec2d(1, 0);
  cv::Vec2d d(ca * ex[0] - sa * ex[1], sa * ex[0] + ca * ex[1]);
  return {t.x, t.y, wrapPi(angleOf(J.inv() * d))};
}

// ---- JSON -------------------------------------------------------------------------------------

using nlohmann::json;

static double num(const json& j, const std::string& path) {
  if (!j.is_number()) throw InputError("", path, "expected a number");
  double v = j.get<double>();
  if (!std::isfinite(v)) throw InputError("", path, "expected a finite number");
  return v;
}

static Vec2 pair(const json& j, const std::string& path) {
  if (!j.is_array() || j.size() != 2) throw InputError("", path, "expected [x, y]");
  return {num(j[0], path + "/0"), num(j[1], path + "/1")};
}

Calibration parseCalibration(const std::string& text) {
  json j;
  try {
    j = jsonread::parseText(text, "");
  } catch (const InputError& e) {
    throw InputError("", "/camera" + e.json_path, e.reason);
  }
  if (!j.is_object()) throw InputError("", "/camera", "expected an object");
  for (auto it = j.begin(); it != j.end(); ++it)
    if (it.key() != "image_size" && it.key() != "homography" && it.key() != "points" && it.key() != "format" &&
        it.key() != "mirrored")
      throw InputError("", "/camera/" + it.key(), "unknown key (expected image_size, homography, points)");
  int w = 512, h = 484;
  if (j.contains("image_size")) {
    Vec2 s = pair(j["image_size"], "/camera/image_size");
    if (s.x < 1 || s.y < 1 || s.x != std::floor(s.x) || s.y != std::floor(s.y) || s.x > 1e5 || s.y > 1e5)
      throw InputError("", "/camera/image_size", "expected two positive whole numbers");
    w = int(s.x);
    h = int(s.y);
  }
  std::vector<CalibrationPoint> pts;
  if (j.contains("points")) {
    const json& a = j["points"];
    if (!a.is_array()) throw InputError("", "/camera/points", "expected an array");
    for (size_t i = 0; i < a.size(); ++i) {
      std::string p = "/camera/points/" + std::to_string(i);
      if (!a[i].is_object() || !a[i].contains("table") || !a[i].contains("image"))
        throw InputError("", p, "expected {\"table\": [x, y], \"image\": [u, v]}");
      pts.push_back({pair(a[i]["table"], p + "/table"), pair(a[i]["image"], p + "/image")});
    }
  }
  if (j.contains("homography")) {
    const json& m = j["homography"];
    if (!m.is_array() || m.size() != 3) throw InputError("", "/camera/homography", "expected a 3 × 3 array");
    cv::Matx33d H;
    for (int r = 0; r < 3; ++r) {
      std::string p = "/camera/homography/" + std::to_string(r);
      if (!m[r].is_array() || m[r].size() != 3) throw InputError("", p, "expected a row of 3 numbers");
      for (int k = 0; k < 3; ++k) H(r, k) = num(m[r][k], p + "/" + std::to_string(k));
    }
    if (std::abs(H(2, 2)) < 1e-300) throw InputError("", "/camera/homography/2/2", "must not be zero");
    Calibration c = calibrationFromHomography(H, w, h);
    c.points = pts;
    return c;
  }
  if (pts.empty()) throw InputError("", "/camera", "needs a homography or at least 4 points");
  return fitCalibration(pts, w, h);
}

std::string calibrationToJson(const Calibration& c) {
  json j;
  j["image_size"] = {c.width, c.height};
  json H = json::array();
  for (int r = 0; r < 3; ++r) H.push_back({c.table_to_image(r, 0), c.table_to_image(r, 1), c.table_to_image(r, 2)});
  j["homography"] = H;
  json pts = json::array();
  for (const auto& p : c.points) pts.push_back({{"table", {p.table.x, p.table.y}}, {"image", {p.image.x, p.image.y}}});
  j["points"] = pts;
  return j.dump();
}

Calibration syntheticCalibration(double xmin, double ymin, double xmax, double ymax, int width, int height,
                                 double px_per_m, double roll, double tilt) {
  Vec2 mid{0.5 * (xmin + xmax), 0.5 * (ymin + ymax)};
  double half = 0.5 * std::max(xmax - xmin, ymax - ymin);
  Vec2 centre{0.5 * (width - 1), 0.5 * (height - 1)};
  auto project = [&](Vec2 t) {
    Vec2 d = t - mid;
    Vec2 m{-d.x, -d.y};  // seen from below: x to the left; rows grow downwards so y goes up the image
    m = rotate(m, roll);
    double w = 1.0 + tilt * m.y / half;
    return centre + (px_per_m / w) * m;
  };
  std::vector<CalibrationPoint> pts;
  for (Vec2 t : {Vec2{xmin, ymin}, Vec2{xmax, ymin}, Vec2{xmax, ymax}, Vec2{xmin, ymax}, mid})
    pts.push_back({t, project(t)});
  return fitCalibration(pts, width, height);
}

std::vector<Vec2> refineMarks(const cv::Mat& gray, const std::vector<Vec2>& rough, double radius) {
  cv::Mat g;
  if (gray.channels() == 3) cv::cvtColor(gray, g, cv::COLOR_BGR2GRAY); else g = gray;
  g.convertTo(g, CV_32F);
  std::vector<Vec2> out;
  for (Vec2 r0 : rough) {
    // a few passes, each centred on the last centroid, so the window stops biasing the estimate
    Vec2 r = r0;
    for (int pass = 0; pass < 3; ++pass) {
    int x0 = std::max(0, int(std::floor(r.x - radius))), x1 = std::min(g.cols - 1, int(std::ceil(r.x + radius)));
    int y0 = std::max(0, int(std::floor(r.y - radius))), y1 = std::min(g.rows - 1, int(std::ceil(r.y + radius)));
    if (x0 > x1 || y0 > y1) break;
    float lo = 1e9f, hi = -1e9f;
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        if ((x - r.x) * (x - r.x) + (y - r.y) * (y - r.y) > radius * radius) continue;
        lo = std::min(lo, g.at<float>(y, x));
        hi = std::max(hi, g.at<float>(y, x));
      }
    if (hi - lo < 20) { r = r0; break; }  // no contrast: nothing to snap to
    // darkness above the bright level, weighted so anti-aliased rims count by their coverage
    double sw = 0, sx = 0, sy = 0;
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        if ((x - r.x) * (x - r.x) + (y - r.y) * (y - r.y) > radius * radius) continue;
        double wgt = std::clamp((hi - g.at<float>(y, x)) / (hi - lo) * 1.25 - 0.125, 0.0, 1.0);
        if (wgt < 0.1) continue;
        sw += wgt; sx += wgt * x; sy += wgt * y;
      }
    if (sw <= 0) break;
    r = {sx / sw, sy / sw};
    }
    out.push_back(r);
  }
  return out;
}

} // namespace lcnp
