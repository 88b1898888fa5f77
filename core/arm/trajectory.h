#pragma once
// Joint-space trajectories of the 35 Hz controller (thesis §5.3.1, after Craig 1986): linear
// interpolation with a per-joint velocity limit, QLQ (linear segments with parabolic blends) and
// quintic. Every segment runs from rest to rest along the straight joint-space line q0 → q1:
// q(t) = q0 + s(t)·(q1 − q0), so all joints start and arrive together and the slowest joint
// (relative to its limits) sets the pace.
#include "core/arm/puma.h"

#include <optional>
#include <string>
#include <vector>

namespace lcnp {

enum class Interpolation { Linear, QLQ, Quintic };
const char* interpolationName(Interpolation i);  // "linear", "qlq", "quintic"
std::optional<Interpolation> parseInterpolation(const std::string& s);

/// Per-joint speed and acceleration limits, rad/s and rad/s².
struct JointRates {
  Joints vmax, amax;
};
/// Operating limits for the pushing rig: 1 rad/s, 2 rad/s² on joints 1–3 and 2 rad/s, 4 rad/s² on
/// the wrist. Chosen as a slow, quasi-static setting; no datasheet figure is claimed.
JointRates pumaDefaultRates();
/// Why the rates are unusable (non-positive, not finite), or nullopt.
std::optional<std::string> ratesProblem(const JointRates& r);

/// The normalised time scaling s: [0, T] → [0, 1] of one rest-to-rest segment.
struct TimeScaling {
  Interpolation kind = Interpolation::QLQ;
  double T = 0;   // duration, s
  double tb = 0;  // QLQ blend time (each end), s
  double s(double t) const;
  double sd(double t) const;   // ds/dt
  double sdd(double t) const;  // d²s/dt² (linear: 0 inside, the ends are velocity steps)
};

struct TrajectorySample {
  Joints q = Joints::Zero(), qd = Joints::Zero(), qdd = Joints::Zero();
};

struct JointSegment {
  Joints q0 = Joints::Zero(), q1 = Joints::Zero();
  TimeScaling scaling;
  double duration() const { return scaling.T; }
  /// t is clamped to [0, T].
  TrajectorySample sample(double t) const;
};

/// The minimum-time segment q0 → q1 of the given kind within `rates` (velocities only for Linear),
/// lasting at least `min_duration` seconds. Throws std::invalid_argument on bad rates.
JointSegment planSegment(const Joints& q0, const Joints& q1, Interpolation kind, const JointRates& rates,
                         double min_duration = 0);

/// Segments played one after another.
struct JointTrajectory {
  std::vector<JointSegment> segments;
  double duration() const;
  /// t is clamped to [0, duration]; before any segment the start is held.
  TrajectorySample sample(double t) const;
  Joints start() const;
  Joints end() const;
};

/// One rest-to-rest segment between each pair of successive waypoints.
JointTrajectory planThrough(const std::vector<Joints>& waypoints, Interpolation kind, const JointRates& rates);

/// The largest |q̇_j| / vmax_j and |q̈_j| / amax_j over samples every `dt` seconds (plus the ends);
/// ≤ 1 means the limits hold. Linear segments report only velocity (acceleration ratio 0).
struct RateUse {
  double velocity = 0, acceleration = 0;
};
RateUse rateUse(const JointTrajectory& tr, const JointRates& rates, double dt = 1e-3);

} // namespace lcnp
