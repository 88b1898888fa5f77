#include "core/vision/features.h"

#include <opencv2/imgproc.hpp>

#include <cmath>

namespace lcnp {

static void gradient2x2(const cv::Mat& s, cv::Mat& gx, cv::Mat& gy) {
  int w = s.cols - 1, h = s.rows - 1;
  gx.create(h, w, CV_32F);
  gy.create(h, w, CV_32F);
  for (int y = 0; y < h; ++y) {
    const float* a = s.ptr<float>(y);
    const float* b = s.ptr<float>(y + 1);
    float* px = gx.ptr<float>(y);
    float* py = gy.ptr<float>(y);
    for (int x = 0; x < w; ++x) {
      // the mask [-1 1; -1 1] and its transpose, halved so the magnitude is grey levels per pixel
      px[x] = 0.5f * ((a[x + 1] - a[x]) + (b[x + 1] - b[x]));
      py[x] = 0.5f * ((b[x] - a[x]) + (b[x + 1] - a[x + 1]));
    }
  }
}

static void interestingPoints(FeatureLevel& L, const FeatureParams& p, int border) {
  const cv::Mat& gx = L.gx;
  const cv::Mat& gy = L.gy;
  int w = gx.cols, h = gx.rows;
  if (w <= 0 || h <= 0) return;
  cv::Mat mag2(h, w, CV_32F);
  double sum = 0;
  for (int y = 0; y < h; ++y) {
    const float* px = gx.ptr<float>(y);
    const float* py = gy.ptr<float>(y);
    float* m = mag2.ptr<float>(y);
    double row = 0;
    for (int x = 0; x < w; ++x) {
      m[x] = px[x] * px[x] + py[x] * py[x];
      row += std::sqrt(m[x]);
    }
    sum += row;
  }
  double mean = sum / (double(w) * h);
  L.threshold = float(std::max(p.rel_threshold * mean, p.abs_threshold));
  float t2 = L.threshold * L.threshold;
  // the stencil [1 0; 0 0] read as: left, up and up-left neighbours already interesting → skip
  std::vector<uint8_t> prev(w + 1, 0), cur(w + 1, 0);  // index x + 1, so x = −1 reads 0
  L.points.clear();
  for (int y = 0; y < h; ++y) {
    std::fill(cur.begin(), cur.end(), 0);
    const float* m = mag2.ptr<float>(y);
    const float* px = gx.ptr<float>(y);
    const float* py = gy.ptr<float>(y);
    bool rowOk = y >= border && y < h - border;
    for (int x = 0; x < w; ++x) {
      if (m[x] <= t2 || !rowOk || x < border || x >= w - border) continue;
      if (cur[x] || prev[x + 1] || prev[x]) continue;
      cur[x + 1] = 1;
      float ang = std::atan2(py[x], px[x]) * float(180.0 / CV_PI);
      if (ang < 0) ang += 360.f;
      if (ang >= 360.f) ang -= 360.f;
      L.points.push_back({x + 0.5f, y + 0.5f, ang, std::sqrt(m[x])});
    }
    std::swap(prev, cur);
  }
}

std::vector<FeatureLevel> buildFeatures(const cv::Mat& gray, const FeatureParams& p, int border) {
  std::vector<FeatureLevel> out;
  cv::Mat f;
  gray.convertTo(f, CV_32F);
  if (p.smooth_sigma > 0) cv::GaussianBlur(f, f, cv::Size(0, 0), p.smooth_sigma, 0, cv::BORDER_REPLICATE);
  int scale = 1;
  for (int l = 0; l < std::max(1, p.levels); ++l) {
    if (l > 0) {
      if (f.cols < 8 || f.rows < 8) break;
      cv::Mat d;
      cv::pyrDown(f, d, cv::Size((f.cols + 1) / 2, (f.rows + 1) / 2), cv::BORDER_REPLICATE);
      f = d;
      scale *= 2;
    }
    FeatureLevel L;
    L.scale = scale;
    L.smooth = f;
    gradient2x2(f, L.gx, L.gy);
    interestingPoints(L, p, (border + scale - 1) / scale);
    out.push_back(std::move(L));
  }
  return out;
}

cv::Vec2f sampleGradient(const FeatureLevel& L, float x, float y) {
  // element (i, j) sits at (i + ½, j + ½)
  float u = x - 0.5f, v = y - 0.5f;
  int i = int(std::floor(u)), j = int(std::floor(v));
  if (i < 0 || j < 0 || i + 1 >= L.gx.cols || j + 1 >= L.gx.rows) return {0, 0};
  float a = u - i, b = v - j;
  auto at = [&](const cv::Mat& m) {
    const float* r0 = m.ptr<float>(j);
    const float* r1 = m.ptr<float>(j + 1);
    return (1 - b) * ((1 - a) * r0[i] + a * r0[i + 1]) + b * ((1 - a) * r1[i] + a * r1[i + 1]);
  };
  return {at(L.gx), at(L.gy)};
}

} // namespace lcnp
