#include "core/push/support.h"
#include "core/scene/json_read.h"
#include "core/util/error.h"
#include "core/util/files.h"

#include <nlohmann/json.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace lcnp {

std::vector<double> supportForces(const std::vector<Vec2>& points, Vec2 centre) {
  const int n = static_cast<int>(points.size());
  // Rows x, y, 1 (eq. 4.3), taken relative to the centre so the system is well conditioned.
  Eigen::MatrixXd A(3, n);
  for (int i = 0; i < n; ++i) {
    A(0, i) = points[i].x - centre.x;
    A(1, i) = points[i].y - centre.y;
    A(2, i) = 1.0;
  }
  Eigen::Vector3d b(0.0, 0.0, 1.0);
  Eigen::VectorXd f = A.completeOrthogonalDecomposition().solve(b);  // minimum-norm = pseudo-inverse
  return std::vector<double>(f.data(), f.data() + n);
}

static void clampAndNormalise(SupportSet& s) {
  double sum = 0;
  for (double& w : s.weights) {
    if (w < 0) w = 0;
    sum += w;
  }
  if (sum <= 0) throw InputError("", "", "support forces sum to zero");
  for (double& w : s.weights) w /= sum;
}

SupportSet hullSupport(const Polygon& poly) {
  SupportSet s;
  s.points = convexHull(poly.outer);
  if (s.points.size() < 3) throw InputError("", "", "hull support: the outline's hull is degenerate");
  s.weights = supportForces(s.points, areaCentroid(poly));
  clampAndNormalise(s);
  return s;
}

SupportSet random3Support(const Polygon& poly, std::mt19937_64& rng) {
  const Vec2 c = areaCentroid(poly);
  const double dmax = maxRadius(translated(poly, -c));
  std::uniform_real_distribution<double> radius(0.5 * dmax, 0.95 * dmax), angle(0.0, kTwoPi);
  const double rho = radius(rng);
  for (;;) {
    Vec2 p[3];
    for (Vec2& q : p) {
      const double a = angle(rng);
      q = c + rho * Vec2{std::cos(a), std::sin(a)};
    }
    // The reference point must lie strictly inside the triangle (Fig. 4-2b), with some margin
    // so that eq. 4.2 stays well conditioned.
    const double s0 = cross(p[1] - p[0], c - p[0]), s1 = cross(p[2] - p[1], c - p[1]), s2 = cross(p[0] - p[2], c - p[2]);
    const double tri = cross(p[1] - p[0], p[2] - p[0]);
    if (std::abs(tri) < 0.2 * rho * rho) continue;
    if (!((s0 > 0 && s1 > 0 && s2 > 0) || (s0 < 0 && s1 < 0 && s2 < 0))) continue;
    SupportSet s;
    s.points.assign(p, p + 3);
    s.weights = supportForces(s.points, c);
    clampAndNormalise(s);
    return s;
  }
}

double radiusOfGyration(const Polygon& poly) {
  // Second moment of area about the centroid from the loops' edge sums.
  const Vec2 c = areaCentroid(poly);
  auto loopTerms = [&](const Loop& loop, double& a, double& j) {
    const size_t n = loop.size();
    for (size_t i = 0; i < n; ++i) {
      Vec2 p = loop[i] - c, q = loop[(i + 1) % n] - c;
      const double w = cross(p, q);
      a += 0.5 * w;
      j += w * (p.x * p.x + p.x * q.x + q.x * q.x + p.y * p.y + p.y * q.y + q.y * q.y) / 12.0;
    }
  };
  double a = 0, j = 0;
  loopTerms(poly.outer, a, j);
  for (const Loop& h : poly.holes) loopTerms(h, a, j);
  return std::sqrt(std::abs(j / a));
}

SupportSet gyrationTriangleSupport(const Polygon& poly) {
  const Vec2 c = areaCentroid(poly);
  const double rg = radiusOfGyration(poly);
  SupportSet s;
  for (int k = 0; k < 3; ++k) {
    const double a = kPi / 2 + k * kTwoPi / 3;
    s.points.push_back(c + rg * Vec2{std::cos(a), std::sin(a)});
    s.weights.push_back(1.0 / 3.0);
  }
  return s;
}

SupportSet explicitSupport(const std::vector<Vec2>& points, const std::vector<double>& weights) {
  if (points.empty()) throw InputError("", "/points", "support needs at least one point");
  if (!weights.empty() && weights.size() != points.size())
    throw InputError("", "/weights", "support has " + std::to_string(points.size()) + " points but " +
                                         std::to_string(weights.size()) + " weights");
  SupportSet s;
  s.points = points;
  s.weights = weights.empty() ? std::vector<double>(points.size(), 1.0) : weights;
  for (size_t i = 0; i < s.weights.size(); ++i)
    if (!(s.weights[i] >= 0) || !std::isfinite(s.weights[i]))
      throw InputError("", "/weights/" + std::to_string(i), "support weights must be finite and >= 0");
  double sum = 0;
  for (double w : s.weights) sum += w;
  if (sum <= 0) throw InputError("", "/weights", "support weights sum to zero");
  for (double& w : s.weights) w /= sum;
  return s;
}

SupportSet makeSupport(const Polygon& poly, const SupportModel& model, std::mt19937_64& rng) {
  switch (model.kind) {
    case SupportKind::Hull: return hullSupport(poly);
    case SupportKind::Random3: return random3Support(poly, rng);
    case SupportKind::Points: return explicitSupport(model.points, model.weights);
  }
  return hullSupport(poly);
}

SupportModel readSupportFile(const std::string& path) { return parseSupportText(jsonread::readBounded(path), path); }

SupportModel parseSupportText(const std::string& text, const std::string& path) {
  using nlohmann::json;
  const json j = jsonread::parseText(text, path);
  if (!j.is_object() || !j.contains("points") || !j["points"].is_array())
    throw InputError(path, "/points", "a support file needs a \"points\" list of [x, y]");
  SupportModel s;
  s.kind = SupportKind::Points;
  for (size_t i = 0; i < j["points"].size(); ++i) {
    const json& p = j["points"][i];
    if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number())
      throw InputError(path, "/points/" + std::to_string(i), "expected [x, y]");
    s.points.push_back({p[0].get<double>(), p[1].get<double>()});
  }
  if (j.contains("weights")) {
    if (!j["weights"].is_array()) throw InputError(path, "/weights", "expected a list of numbers");
    for (size_t i = 0; i < j["weights"].size(); ++i) {
      if (!j["weights"][i].is_number()) throw InputError(path, "/weights/" + std::to_string(i), "expected a number");
      s.weights.push_back(j["weights"][i].get<double>());
    }
  }
  try {
    (void)explicitSupport(s.points, s.weights);  // validates lengths and signs
  } catch (const InputError& e) {
    throw InputError(path, e.json_path, e.reason);
  }
  return s;
}

} // namespace lcnp
