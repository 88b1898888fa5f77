#include "core/arm/trajectory.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace lcnp {

const char* interpolationName(Interpolation i) {
  switch (i) {
    case Interpolation::Linear: return "linear";
    case Interpolation::QLQ: return "qlq";
    case Interpolation::Quintic: return "quintic";
  }
  return "?";
}

std::optional<Interpolation> parseInterpolation(const std::string& s) {
  if (s == "linear") return Interpolation::Linear;
  if (s == "qlq") return Interpolation::QLQ;
  if (s == "quintic") return Interpolation::Quintic;
  return std::nullopt;
}

JointRates pumaDefaultRates() {
  JointRates r;
  r.vmax << 1, 1, 1, 2, 2, 2;
  r.amax << 2, 2, 2, 4, 4, 4;
  return r;
}

std::optional<std::string> ratesProblem(const JointRates& r) {
  for (int i = 0; i < 6; ++i) {
    if (!(std::isfinite(r.vmax[i]) && r.vmax[i] > 0))
      return "joint " + std::to_string(i + 1) + " velocity limit must be a positive number";
    if (!(std::isfinite(r.amax[i]) && r.amax[i] > 0))
      return "joint " + std::to_string(i + 1) + " acceleration limit must be a positive number";
  }
  return std::nullopt;
}

// ---- time scaling ----------------------------------------------------------------------------

namespace {
// Quintic rest-to-rest: s(τ) = 10τ³ − 15τ⁴ + 6τ⁵; peak ds/dτ = 15/8, peak d²s/dτ² = 10/√3.
constexpr double kQuinticPeakVel = 15.0 / 8.0;
const double kQuinticPeakAcc = 10.0 / std::sqrt(3.0);
}

double TimeScaling::s(double t) const {
  if (T <= 0) return 1;
  t = std::clamp(t, 0.0, T);
  switch (kind) {
    case Interpolation::Linear: return t / T;
    case Interpolation::Quintic: {
      const double u = t / T;
      return u * u * u * (10 + u * (-15 + 6 * u));
    }
    case Interpolation::QLQ: {
      const double vc = 1 / (T - tb), a = vc / tb;
      if (t < tb) return 0.5 * a * t * t;
      if (t <= T - tb) return 0.5 * a * tb * tb + vc * (t - tb);
      const double r = T - t;
      return 1 - 0.5 * a * r * r;
    }
  }
  return 1;
}

double TimeScaling::sd(double t) const {
  if (T <= 0 || t < 0 || t > T) return 0;
  switch (kind) {
    case Interpolation::Linear: return 1 / T;
    case Interpolation::Quintic: {
      const double u = t / T;
      return 30 * u * u * (1 - u) * (1 - u) / T;
    }
    case Interpolation::QLQ: {
      const double vc = 1 / (T - tb), a = vc / tb;
      if (t < tb) return a * t;
      if (t <= T - tb) return vc;
      return a * (T - t);
    }
  }
  return 0;
}

double TimeScaling::sdd(double t) const {
  if (T <= 0 || t < 0 || t > T) return 0;
  switch (kind) {
    case Interpolation::Linear: return 0;
    case Interpolation::Quintic: {
      const double u = t / T;
      return 60 * u * (1 - u) * (1 - 2 * u) / (T * T);
    }
    case Interpolation::QLQ: {
      const double vc = 1 / (T - tb), a = vc / tb;
      if (t < tb) return a;
      if (t <= T - tb) return 0;
      return -a;
    }
  }
  return 0;
}

TrajectorySample JointSegment::sample(double t) const {
  const Joints dq = q1 - q0;
  TrajectorySample s;
  s.q = q0 + scaling.s(t) * dq;
  s.qd = scaling.sd(t) * dq;
  s.qdd = scaling.sdd(t) * dq;
  return s;
}

JointSegment planSegment(const Joints& q0, const Joints& q1, Interpolation kind, const JointRates& rates,
                         double min_duration) {
  if (auto p = ratesProblem(rates)) throw std::invalid_argument("planSegment: " + *p);
  if (!q0.allFinite() || !q1.allFinite()) throw std::invalid_argument("planSegment: joint values must be finite");
  JointSegment seg;
  seg.q0 = q0;
  seg.q1 = q1;
  seg.scaling.kind = kind;
  // Limits on the scaling: |Δq_j|·ṡ ≤ vmax_j and |Δq_j|·s̈ ≤ amax_j for every joint.
  double V = INFINITY, A = INFINITY;
  for (int j = 0; j < 6; ++j) {
    const double d = std::abs(q1[j] - q0[j]);
    if (d == 0) continue;
    V = std::min(V, rates.vmax[j] / d);
    A = std::min(A, rates.amax[j] / d);
  }
  min_duration = std::max(0.0, min_duration);
  if (!std::isfinite(V)) {  // no motion: a pause of min_duration
    seg.scaling.T = min_duration;
    seg.scaling.tb = min_duration / 2;
    return seg;
  }
  switch (kind) {
    case Interpolation::Linear: seg.scaling.T = std::max(1 / V, min_duration); break;
    case Interpolation::Quintic:
      seg.scaling.T = std::max({kQuinticPeakVel / V, std::sqrt(kQuinticPeakAcc / A), min_duration});
      break;
    case Interpolation::QLQ: {
      double T, tb;
      if (V * V / A < 1) {  // reaches the cruise speed V
        tb = V / A;
        T = 1 / V + tb;
      } else {  // triangular: the blends meet in the middle
        tb = 1 / std::sqrt(A);
        T = 2 * tb;
      }
      if (T < min_duration) {  // stretched: keep the acceleration at A, shorten the blends
        T = min_duration;
        tb = 0.5 * (T - std::sqrt(std::max(0.0, T * T - 4 / A)));
      }
      seg.scaling.T = T;
      seg.scaling.tb = tb;
      break;
    }
  }
  return seg;
}

// ---- trajectories ------------------------------------------------------------------------------

double JointTrajectory::duration() const {
  double T = 0;
  for (const JointSegment& s : segments) T += s.duration();
  return T;
}

Joints JointTrajectory::start() const { return segments.empty() ? Joints::Zero() : segments.front().q0; }
Joints JointTrajectory::end() const { return segments.empty() ? Joints::Zero() : segments.back().q1; }

TrajectorySample JointTrajectory::sample(double t) const {
  if (segments.empty()) return {};
  if (t <= 0) return segments.front().sample(0);
  for (const JointSegment& s : segments) {
    if (t <= s.duration()) return s.sample(t);
    t -= s.duration();
  }
  return segments.back().sample(segments.back().duration());
}

JointTrajectory planThrough(const std::vector<Joints>& waypoints, Interpolation kind, const JointRates& rates) {
  JointTrajectory tr;
  for (size_t i = 1; i < waypoints.size(); ++i) tr.segments.push_back(planSegment(waypoints[i - 1], waypoints[i], kind, rates));
  return tr;
}

RateUse rateUse(const JointTrajectory& tr, const JointRates& rates, double dt) {
  RateUse u;
  for (const JointSegment& seg : tr.segments) {
    const double T = seg.duration();
    const int n = std::max(2, int(std::ceil(T / dt)) + 1);
    for (int k = 0; k < n; ++k) {
      const double t = T * k / (n - 1);
      const TrajectorySample s = seg.sample(t);
      u.velocity = std::max(u.velocity, (s.qd.array().abs() / rates.vmax.array()).maxCoeff());
      u.acceleration = std::max(u.acceleration, (s.qdd.array().abs() / rates.amax.array()).maxCoeff());
    }
  }
  return u;
}

} // namespace lcnp
