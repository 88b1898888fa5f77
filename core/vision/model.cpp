#include "core/vision/model.h"
#include "core/util/error.h"
#include "core/vision/synthetic.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <map>

namespace lcnp {

static constexpr int kPad = 16;  // replicated margin so the coarse levels see the whole object

static float circularMeanDeg(const std::vector<float>& a) {
  double s = 0, c = 0;
  for (float v : a) {
    s += std::sin(v * CV_PI / 180.0);
    c += std::cos(v * CV_PI / 180.0);
  }
  double m = std::atan2(s, c) * 180.0 / CV_PI;
  return float(m < 0 ? m + 360.0 : m);
}

static ModelLevel buildLevel(const FeatureLevel& F, float ref_x, float ref_y, float bin_deg, int min_entries) {
  ModelLevel M;
  M.scale = F.scale;
  M.ref_x = ref_x;
  M.ref_y = ref_y;
  M.points_before_filter = int(F.points.size());
  std::map<int, std::vector<int>> bins;  // gradient-angle bin → points
  for (int i = 0; i < int(F.points.size()); ++i) bins[int(F.points[i].angle_deg / bin_deg)].push_back(i);
  // the histogram filter; a shape without straight edges (all rows thin) keeps everything instead
  size_t kept = 0;
  for (auto& [b, v] : bins) if (int(v.size()) >= min_entries) kept += v.size();
  int need = kept >= 0.3 * F.points.size() ? min_entries : 1;
  for (auto& [b, v] : bins) {
    if (int(v.size()) < need) continue;
    ModelLevel::Row row;
    std::vector<float> angles;
    row.begin = int(M.offsets.size());
    for (int i : v) {
      const EdgePoint& e = F.points[i];
      M.offsets.push_back({ref_x - e.x, ref_y - e.y});
      angles.push_back(e.angle_deg);
      M.radius = std::max(M.radius, float(std::hypot(ref_x - e.x, ref_y - e.y)));
    }
    row.end = int(M.offsets.size());
    row.angle_deg = circularMeanDeg(angles);
    M.rows.push_back(row);
  }
  const int n = int(M.offsets.size());
  M.rot.resize(size_t(360) * n * 2);
  for (int a = 0; a < 360; ++a) {
    float c = std::cos(a * float(CV_PI / 180)), s = std::sin(a * float(CV_PI / 180));
    for (int e = 0; e < n; ++e) {
      float ox = c * M.offsets[e][0] - s * M.offsets[e][1], oy = s * M.offsets[e][0] + c * M.offsets[e][1];
      // a point at stencil corner (x, y) sits at (x + ½, y + ½): its vote is (x, y) + round(½ + o)
      M.rot[(size_t(a) * n + e) * 2] = int16_t(std::lround(std::floor(0.5f + ox + 0.5f)));
      M.rot[(size_t(a) * n + e) * 2 + 1] = int16_t(std::lround(std::floor(0.5f + oy + 0.5f)));
    }
  }
  return M;
}

// Sub-pixel edges: non-maximum suppression of the Sobel magnitude along the gradient, parabola fit.
static std::vector<ModelEdge> subpixelEdges(const cv::Mat& smooth, float thr, float ref_x, float ref_y, int border) {
  cv::Mat gx, gy;
  cv::Sobel(smooth, gx, CV_32F, 1, 0, 3, 1.0 / 8.0, 0, cv::BORDER_REPLICATE);
  cv::Sobel(smooth, gy, CV_32F, 0, 1, 3, 1.0 / 8.0, 0, cv::BORDER_REPLICATE);
  cv::Mat mag;
  cv::magnitude(gx, gy, mag);
  auto bil = [&](float x, float y) {
    int i = int(std::floor(x)), j = int(std::floor(y));
    i = std::clamp(i, 0, mag.cols - 2);
    j = std::clamp(j, 0, mag.rows - 2);
    float a = x - i, b = y - j;
    return (1 - b) * ((1 - a) * mag.at<float>(j, i) + a * mag.at<float>(j, i + 1)) +
           b * ((1 - a) * mag.at<float>(j + 1, i) + a * mag.at<float>(j + 1, i + 1));
  };
  std::vector<ModelEdge> out;
  for (int y = std::max(1, border); y < mag.rows - std::max(1, border); ++y)
    for (int x = std::max(1, border); x < mag.cols - std::max(1, border); ++x) {
      float m0 = mag.at<float>(y, x);
      if (m0 < thr) continue;
      float dx = gx.at<float>(y, x) / m0, dy = gy.at<float>(y, x) / m0;
      float mm = bil(x - dx, y - dy), mp = bil(x + dx, y + dy);
      if (!(m0 >= mm && m0 > mp)) continue;
      float den = mm - 2 * m0 + mp;
      float d = den < 0 ? 0.5f * (mm - mp) / den : 0.f;
      d = std::clamp(d, -0.5f, 0.5f);
      out.push_back({x + d * dx - ref_x, y + d * dy - ref_y, dx, dy});
    }
  return out;
}

// Fraction of edges that land on an edge of like normal when the model turns by `a` about c.
static double selfMatch(const std::vector<ModelEdge>& E, const std::vector<std::vector<int>>& grid, int gw, int gh,
                        float ox, float oy, float cx, float cy, float a) {
  float c = std::cos(a), s = std::sin(a);
  int hit = 0;
  for (const ModelEdge& e : E) {
    float px = cx + c * (e.qx - cx) - s * (e.qy - cy), py = cy + s * (e.qx - cx) + c * (e.qy - cy);
    float nx = c * e.nx - s * e.ny, ny = s * e.nx + c * e.ny;
    int gx = int(std::lround(px - ox)), gy = int(std::lround(py - oy));
    bool found = false;
    for (int j = gy - 1; j <= gy + 1 && !found; ++j)
      for (int i = gx - 1; i <= gx + 1 && !found; ++i) {
        if (i < 0 || j < 0 || i >= gw || j >= gh) continue;
        for (int k : grid[size_t(j) * gw + i]) {
          const ModelEdge& f = E[k];
          if ((f.qx - px) * (f.qx - px) + (f.qy - py) * (f.qy - py) <= 1.0f && f.nx * nx + f.ny * ny > 0.94f) {
            found = true;
            break;
          }
        }
      }
    hit += found;
  }
  return E.empty() ? 0.0 : double(hit) / E.size();
}

// The centre a symmetric shape turns about: the centroid of its dark area (Otsu mask), relative
// to the reference point. (The edges' mean is not: edge points are denser along some directions.)
static cv::Point2f darkCentroid(const cv::Mat& gray, float ref_x, float ref_y) {
  cv::Mat bin;
  cv::threshold(gray, bin, 0, 255, cv::THRESH_BINARY_INV | cv::THRESH_OTSU);
  cv::Moments mo = cv::moments(bin, true);
  if (mo.m00 <= 0) return {0, 0};
  return {float(mo.m10 / mo.m00) - ref_x, float(mo.m01 / mo.m00) - ref_y};
}

static void findSymmetry(Model& M, double need) {
  const auto& E = M.edges;
  if (E.size() < 8) return;
  cv::Point2f cc = darkCentroid(M.image, M.ref_x, M.ref_y);
  float cx = cc.x, cy = cc.y;
  float ox = 1e9f, oy = 1e9f, mx = -1e9f, my = -1e9f;
  for (auto& e : E) { ox = std::min(ox, e.qx); oy = std::min(oy, e.qy); mx = std::max(mx, e.qx); my = std::max(my, e.qy); }
  ox -= 2; oy -= 2;
  int gw = int(mx - ox) + 4, gh = int(my - oy) + 4;
  std::vector<std::vector<int>> grid(size_t(gw) * gh);
  for (int k = 0; k < int(E.size()); ++k) {
    int i = int(std::lround(E[k].qx - ox)), j = int(std::lround(E[k].qy - oy));
    if (i >= 0 && j >= 0 && i < gw && j < gh) grid[size_t(j) * gw + i].push_back(k);
  }
  // evaluated lazily: only small turns and the divisors of 360° that a k-fold symmetry needs
  std::vector<double> match(360, -1.0);
  auto at = [&](int a) {
    a = std::clamp(a, 1, 359);
    if (match[a] < 0) match[a] = selfMatch(E, grid, gw, gh, ox, oy, cx, cy, float(a * CV_PI / 180));
    return match[a];
  };
  // small turns match trivially near the centre: start past the first drop
  int first = 1;
  while (first < 180 && at(first) >= 0.5) ++first;
  if (first >= 180) {  // matches at every angle: a disc
    M.symmetry_order = 0;
  } else {
    M.symmetry_order = 1;
    for (int k = 12; k >= 2; --k) {
      bool all = true;
      for (int m = 1; m < k && all; ++m) {
        int a = int(std::lround(360.0 * m / k));
        double best = 0;
        for (int d = -1; d <= 1 && best < need; ++d) best = std::max(best, at(a + d));
        all = best >= need && 360.0 / k > first;
      }
      if (all) { M.symmetry_order = k; break; }
    }
  }
  M.sym_cx = cx;
  M.sym_cy = cy;
}

static Loop outlineOf(const cv::Mat& gray, float ref_x, float ref_y) {
  cv::Mat bin;
  cv::threshold(gray, bin, 0, 255, cv::THRESH_BINARY_INV | cv::THRESH_OTSU);  // dark object → 255
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(bin, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  Loop out;
  if (contours.empty()) return out;
  size_t best = 0;
  for (size_t i = 1; i < contours.size(); ++i)
    if (cv::contourArea(contours[i]) > cv::contourArea(contours[best])) best = i;
  std::vector<cv::Point> approx;
  cv::approxPolyDP(contours[best], approx, 1.0, true);
  for (auto& p : approx) out.push_back({p.x - ref_x, p.y - ref_y});
  return out;
}

Model buildModel(const cv::Mat& gray_in, const std::string& name, const ModelParams& p) {
  if (gray_in.empty() || gray_in.cols < 8 || gray_in.rows < 8)
    throw InputError(name, "", "model image is empty or smaller than 8 × 8 pixels");
  if (gray_in.cols > kMaxModelSide || gray_in.rows > kMaxModelSide)
    throw InputError(name, "", "model image is " + std::to_string(gray_in.cols) + " × " + std::to_string(gray_in.rows) +
                                   " pixels, larger than the " + std::to_string(kMaxModelSide) + " × " +
                                   std::to_string(kMaxModelSide) + " accepted");
  cv::Mat gray;
  if (gray_in.type() != CV_8U) gray_in.convertTo(gray, CV_8U); else gray = gray_in;
  Model M;
  M.name = name;
  M.image = gray.clone();
  M.ref_x = 0.5f * (gray.cols - 1);
  M.ref_y = 0.5f * (gray.rows - 1);
  cv::Mat padded;
  cv::copyMakeBorder(gray, padded, kPad, kPad, kPad, kPad, cv::BORDER_REPLICATE);
  std::vector<FeatureLevel> F = buildFeatures(padded, p.features, kPad);
  float rx = M.ref_x + kPad, ry = M.ref_y + kPad;
  for (size_t l = 0; l < F.size(); ++l) {
    float bin = p.row_bin_deg.empty() ? 2.f : p.row_bin_deg[std::min(l, p.row_bin_deg.size() - 1)];
    ModelLevel L = buildLevel(F[l], rx / F[l].scale, ry / F[l].scale, bin, p.min_row_entries);
    if (L.offsets.empty()) break;  // too small at this resolution: stop the pyramid here
    M.levels.push_back(std::move(L));
  }
  if (M.levels.empty())
    throw InputError(name, "", "model image has no edge above the threshold (is the object dark on a bright background?)");
  M.edges = subpixelEdges(F[0].smooth, 0.8f * F[0].threshold, rx, ry, kPad);
  if (M.edges.size() < 8) throw InputError(name, "", "model image has too few edge points");
  for (auto& e : M.edges) M.radius = std::max(M.radius, std::hypot(e.qx, e.qy));
  findSymmetry(M, p.symmetry_match);
  M.outline = outlineOf(gray, M.ref_x, M.ref_y);
  return M;
}

Model buildModelFromPolygon(const Polygon& poly, const cv::Matx22d& A, const std::string& name, const ModelParams& p,
                            double object_level, double background, double blur_sigma) {
  if (poly.outer.size() < 3) throw InputError(name, "", "model polygon has fewer than 3 vertices");
  auto map = [&](Vec2 v) { return Vec2{A(0, 0) * v.x + A(0, 1) * v.y, A(1, 0) * v.x + A(1, 1) * v.y}; };
  double r = 0;
  for (Vec2 v : poly.outer) r = std::max(r, norm(map(v)));
  int half = int(std::ceil(r)) + 6;
  int size = 2 * half + 1;  // odd, so the centre is a pixel centre for every peer
  if (size > 4000) throw InputError(name, "", "model polygon is too large for the camera scale");
  Vec2 c{double(half), double(half)};
  Polygon px;
  for (Vec2 v : poly.outer) px.outer.push_back(c + map(v));
  for (const Loop& h : poly.holes) {
    Loop l;
    for (Vec2 v : h) l.push_back(c + map(v));
    px.holes.push_back(l);
  }
  SyntheticCamera cam;
  cam.noise_sigma = 0;
  cam.blur_sigma = blur_sigma;
  cv::Mat img = applySensor(cam, renderPolygonsPx(size, size, {{px, object_level}}, background), 0);
  Model M = buildModel(img, name, p);
  M.outline.clear();
  for (Vec2 v : px.outer) M.outline.push_back(v - c);
  return M;
}

} // namespace lcnp
