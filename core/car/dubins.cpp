// Dubins words in closed form (the normalized formulation: d = distance / radius, α and β the
// headings relative to the line from a to b), checked by integration.
#include "core/car/dubins.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace lcnp {

namespace {

double mod2pi(double a) { return wrapTwoPi(a); }

struct Word {
  const char* name;
  int turns[3];  // +1 left, 0 straight, -1 right
};
constexpr Word kWords[6] = {{"LSL", {1, 0, 1}},  {"RSR", {-1, 0, -1}}, {"LSR", {1, 0, -1}},
                            {"RSL", {-1, 0, 1}}, {"RLR", {-1, 1, -1}}, {"LRL", {1, -1, 1}}};

// Piece lengths (in radii) of word w from (0, 0, α) to (d, 0, β), when it exists.
std::optional<std::array<double, 3>> solve(int w, double d, double alpha, double beta) {
  const double sa = std::sin(alpha), sb = std::sin(beta), ca = std::cos(alpha), cb = std::cos(beta);
  const double cab = std::cos(alpha - beta), d2 = d * d;
  switch (w) {
    case 0: {  // LSL
      const double p2 = 2 + d2 - 2 * cab + 2 * d * (sa - sb);
      if (p2 < 0) return std::nullopt;
      const double t1 = std::atan2(cb - ca, d + sa - sb);
      return std::array<double, 3>{mod2pi(t1 - alpha), std::sqrt(p2), mod2pi(beta - t1)};
    }
    case 1: {  // RSR
      const double p2 = 2 + d2 - 2 * cab + 2 * d * (sb - sa);
      if (p2 < 0) return std::nullopt;
      const double t1 = std::atan2(ca - cb, d - sa + sb);
      return std::array<double, 3>{mod2pi(alpha - t1), std::sqrt(p2), mod2pi(t1 - beta)};
    }
    case 2: {  // LSR
      const double p2 = -2 + d2 + 2 * cab + 2 * d * (sa + sb);
      if (p2 < 0) return std::nullopt;
      const double p = std::sqrt(p2);
      const double t0 = std::atan2(-ca - cb, d + sa + sb) - std::atan2(-2.0, p);
      return std::array<double, 3>{mod2pi(t0 - alpha), p, mod2pi(t0 - beta)};
    }
    case 3: {  // RSL
      const double p2 = -2 + d2 + 2 * cab - 2 * d * (sa + sb);
      if (p2 < 0) return std::nullopt;
      const double p = std::sqrt(p2);
      const double t0 = std::atan2(ca + cb, d - sa - sb) - std::atan2(2.0, p);
      return std::array<double, 3>{mod2pi(alpha - t0), p, mod2pi(beta - t0)};
    }
    case 4: {  // RLR
      const double c = (6 - d2 + 2 * cab + 2 * d * (sa - sb)) / 8;
      if (std::abs(c) > 1) return std::nullopt;
      const double phi = std::atan2(ca - cb, d - sa + sb);
      const double p = mod2pi(kTwoPi - std::acos(c));
      const double t = mod2pi(alpha - phi + mod2pi(p / 2));
      return std::array<double, 3>{t, p, mod2pi(alpha - beta - t + mod2pi(p))};
    }
    default: {  // LRL
      const double c = (6 - d2 + 2 * cab + 2 * d * (sb - sa)) / 8;
      if (std::abs(c) > 1) return std::nullopt;
      const double phi = std::atan2(ca - cb, d + sa - sb);
      const double p = mod2pi(kTwoPi - std::acos(c));
      const double t = mod2pi(-alpha - phi + p / 2);
      return std::array<double, 3>{t, p, mod2pi(beta - alpha - t + mod2pi(p))};
    }
  }
}

bool samePose(const Pose2& p, const Pose2& q, double tol) {
  return std::hypot(p.x - q.x, p.y - q.y) <= tol && std::abs(wrapPi(p.theta - q.theta)) <= tol;
}

} // namespace

Pose2 drivePieces(const CarParams& car, const Pose2& q, const std::vector<CarPiece>& pieces) {
  Pose2 p = q;
  for (const CarPiece& c : pieces) p = integrateArc(p, c.action, car.wheelbase, c.time);
  return p;
}

namespace {
// Every word's path from a to b, unchecked, shortest first.
std::vector<DubinsPath> candidates(const CarParams& car, const Pose2& a, const Pose2& b, bool backwards) {
  // Driving backwards from a to b is, read in reverse time, driving forwards from b to a along the
  // same curve with the same steering: solve the forward problem b → a and reverse the pieces.
  const Pose2 from = backwards ? b : a, to = backwards ? a : b;
  const double r = car.minTurnRadius();
  const double dx = to.x - from.x, dy = to.y - from.y;
  const double d = std::hypot(dx, dy) / r;
  const double th = d > 0 ? mod2pi(std::atan2(dy, dx)) : 0.0;
  const double alpha = mod2pi(from.theta - th), beta = mod2pi(to.theta - th);
  const double v = backwards ? -car.v_max : car.v_max;
  std::vector<DubinsPath> out;
  for (int w = 0; w < 6; ++w) {
    auto len = solve(w, d, alpha, beta);
    if (!len) continue;
    DubinsPath path;
    path.word = kWords[w].name;
    for (int i = 0; i < 3; ++i) {
      const int k = backwards ? 2 - i : i;
      path.pieces[size_t(i)] = {CarAction{v, kWords[w].turns[k] * car.phi_max}, (*len)[size_t(k)] * r / car.v_max};
      path.length += (*len)[size_t(k)] * r;
    }
    out.push_back(path);
  }
  std::sort(out.begin(), out.end(), [](const DubinsPath& p, const DubinsPath& q) { return p.length < q.length; });
  return out;
}

bool landsOn(const CarParams& car, const Pose2& a, const Pose2& b, const DubinsPath& path) {
  const Pose2 end = drivePieces(car, a, {path.pieces.begin(), path.pieces.end()});
  return samePose(end, b, 1e-6 * std::max(1.0, car.minTurnRadius()));
}
} // namespace

std::vector<DubinsPath> dubinsPaths(const CarParams& car, const Pose2& a, const Pose2& b, bool backwards) {
  std::vector<DubinsPath> out;
  for (const DubinsPath& p : candidates(car, a, b, backwards))
    if (landsOn(car, a, b, p)) out.push_back(p);
  return out;
}

std::optional<DubinsPath> dubinsShortest(const CarParams& car, const Pose2& a, const Pose2& b, bool backwards) {
  for (const DubinsPath& p : candidates(car, a, b, backwards))
    if (landsOn(car, a, b, p)) return p;
  return std::nullopt;
}

} // namespace lcnp
