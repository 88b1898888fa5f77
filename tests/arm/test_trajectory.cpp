// Joint-space trajectories: linear (slowest joint sets the pace), QLQ and quintic.
#include "core/arm/trajectory.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace lcnp;

namespace {
Joints J(double a, double b, double c, double d, double e, double f) {
  Joints q;
  q << a, b, c, d, e, f;
  return q;
}
JointRates rates() {
  JointRates r;
  r.vmax = J(1.0, 0.8, 1.2, 2.0, 2.0, 3.0);
  r.amax = J(2.0, 1.5, 2.5, 4.0, 4.0, 6.0);
  return r;
}
// Largest change of x over successive samples (dt apart) of a segment.
template <class F>
double maxJump(const JointSegment& s, double dt, F f) {
  double jump = 0;
  Joints prev = f(s.sample(0));
  for (double t = dt; t <= s.duration() + 1e-12; t += dt) {
    const Joints cur = f(s.sample(t));
    jump = std::max(jump, (cur - prev).cwiseAbs().maxCoeff());
    prev = cur;
  }
  return jump;
}
} // namespace

TEST(Trajectory, LinearSlowestJointSetsThePace) {
  const Joints q0 = J(0, 0, 0, 0, 0, 0), q1 = J(0.5, -0.4, 0.3, 1.0, 0.2, -2.4);
  const JointSegment s = planSegment(q0, q1, Interpolation::Linear, rates());
  // |Δq|/vmax = 0.5, 0.5, 0.25, 0.5, 0.1, 0.8 → joint 6 sets T = 0.8 s.
  EXPECT_NEAR(s.duration(), 0.8, 1e-12);
  const TrajectorySample mid = s.sample(0.3);
  EXPECT_NEAR(std::abs(mid.qd[5]), rates().vmax[5], 1e-12);  // the pacing joint runs at its limit
  for (int j = 0; j < 6; ++j) {
    EXPECT_NEAR(mid.qd[j], (q1[j] - q0[j]) / 0.8, 1e-12);     // constant velocity, all arrive together
    EXPECT_LE(std::abs(mid.qd[j]), rates().vmax[j] + 1e-12);
    EXPECT_NEAR(mid.q[j], q0[j] + 0.375 * (q1[j] - q0[j]), 1e-12);  // θ(t) = θi + (t/T)(θi+1 − θi)
  }
  EXPECT_TRUE(s.sample(0.8).q.isApprox(q1, 1e-15));
  EXPECT_TRUE(s.sample(5.0).q.isApprox(q1, 1e-15));
  EXPECT_TRUE(s.sample(-1.0).q.isApprox(q0, 1e-15));
}

TEST(Trajectory, QlqVelocityContinuousWithinLimits) {
  const JointRates r = rates();
  for (const Joints& q1 : {J(2.0, 1.0, -1.5, 0.5, 0.2, 0.1),     // long: reaches cruise speed
                           J(0.05, -0.02, 0.01, 0.0, 0.03, 0.0)}) { // short: triangular profile
    const JointSegment s = planSegment(Joints::Zero(), q1, Interpolation::QLQ, r);
    const double dt = 1e-4;
    // velocity continuous: successive samples differ by at most amax·dt
    EXPECT_LE(maxJump(s, dt, [](const TrajectorySample& x) { return x.qd; }), r.amax.maxCoeff() * dt * 1.0001);
    EXPECT_TRUE(s.sample(0).qd.isZero(1e-15));
    EXPECT_TRUE(s.sample(s.duration()).qd.isZero(1e-12));
    EXPECT_TRUE(s.sample(s.duration()).q.isApprox(q1, 1e-12));
    const RateUse u = rateUse(JointTrajectory{{s}}, r, dt);
    EXPECT_LE(u.velocity, 1 + 1e-9);
    EXPECT_LE(u.acceleration, 1 + 1e-9);
    // minimum time: the acceleration limit is met, and the speed limit too when cruising
    EXPECT_NEAR(u.acceleration, 1, 1e-9);
    // the blends are parabolic: constant acceleration inside each blend
    const double tb = s.scaling.tb;
    EXPECT_TRUE(s.sample(0.25 * tb).qdd.isApprox(s.sample(0.75 * tb).qdd, 1e-12));
  }
  const JointSegment cruise = planSegment(Joints::Zero(), J(2.0, 1.0, -1.5, 0.5, 0.2, 0.1), Interpolation::QLQ, r);
  EXPECT_NEAR(rateUse(JointTrajectory{{cruise}}, r, 1e-4).velocity, 1, 1e-9);
  EXPECT_LT(2 * cruise.scaling.tb, cruise.duration());  // a linear middle part
  const JointSegment tri = planSegment(Joints::Zero(), J(0.05, -0.02, 0.01, 0.0, 0.03, 0.0), Interpolation::QLQ, r);
  EXPECT_NEAR(2 * tri.scaling.tb, tri.duration(), 1e-12);
}

TEST(Trajectory, QuinticContinuousToAccelerationRestToRest) {
  const JointRates r = rates();
  const Joints q0 = J(0.1, -0.3, 0.2, 1.0, -0.5, 0.0), q1 = J(1.2, 0.4, -0.8, -0.5, 0.7, 2.0);
  const JointSegment s = planSegment(q0, q1, Interpolation::Quintic, r);
  const double T = s.duration(), h = 1e-5;
  // velocity and acceleration are the derivatives of position and velocity (central differences)
  for (double t = 0.01 * T; t < T; t += 0.049 * T) {
    const Joints v = (s.sample(t + h).q - s.sample(t - h).q) / (2 * h);
    const Joints a = (s.sample(t + h).qd - s.sample(t - h).qd) / (2 * h);
    EXPECT_LT((v - s.sample(t).qd).cwiseAbs().maxCoeff(), 1e-6);
    EXPECT_LT((a - s.sample(t).qdd).cwiseAbs().maxCoeff(), 1e-5);
  }
  // continuous position, velocity and acceleration
  const double dt = 1e-4;
  EXPECT_LT(maxJump(s, dt, [](const TrajectorySample& x) { return x.q; }), 1e-3);
  EXPECT_LT(maxJump(s, dt, [](const TrajectorySample& x) { return x.qd; }), 1e-3);
  EXPECT_LT(maxJump(s, dt, [](const TrajectorySample& x) { return x.qdd; }), 1e-2);
  for (double t : {0.0, T}) {
    EXPECT_TRUE(s.sample(t).qd.isZero(1e-12));
    EXPECT_TRUE(s.sample(t).qdd.isZero(1e-12));
  }
  EXPECT_TRUE(s.sample(T).q.isApprox(q1, 1e-12));
  const RateUse u = rateUse(JointTrajectory{{s}}, r, 1e-4);
  EXPECT_LE(u.velocity, 1 + 1e-9);
  EXPECT_LE(u.acceleration, 1 + 1e-9);
  EXPECT_GT(std::max(u.velocity, u.acceleration), 1 - 1e-6);  // minimum time: one limit is met
}

TEST(Trajectory, MinimumDurationStretches) {
  const JointRates r = rates();
  const Joints q1 = J(0.3, 0.1, 0, 0, 0, 0);
  for (Interpolation k : {Interpolation::Linear, Interpolation::QLQ, Interpolation::Quintic}) {
    const JointSegment s = planSegment(Joints::Zero(), q1, k, r, 4.0);
    EXPECT_NEAR(s.duration(), 4.0, 1e-12) << interpolationName(k);
    EXPECT_TRUE(s.sample(4.0).q.isApprox(q1, 1e-12));
    EXPECT_LE(rateUse(JointTrajectory{{s}}, r).acceleration, 1 + 1e-9);
  }
  const JointSegment still = planSegment(q1, q1, Interpolation::QLQ, r, 0.5);  // a pause
  EXPECT_NEAR(still.duration(), 0.5, 1e-12);
  EXPECT_TRUE(still.sample(0.2).q.isApprox(q1));
}

TEST(Trajectory, ThroughWaypointsPlaysSegmentsInTurn) {
  const std::vector<Joints> w = {Joints::Zero(), J(0.5, 0.2, 0, 0, 0, 0), J(0.5, 0.2, -0.4, 1, 0, 0), J(0, 0, 0, 0, 0, 0.5)};
  for (Interpolation k : {Interpolation::Linear, Interpolation::QLQ, Interpolation::Quintic}) {
    const JointTrajectory tr = planThrough(w, k, rates());
    ASSERT_EQ(tr.segments.size(), 3u);
    double t = 0;
    for (size_t i = 0; i < 3; ++i) {
      EXPECT_TRUE(tr.sample(t).q.isApprox(w[i], 1e-12)) << interpolationName(k) << " waypoint " << i;
      t += tr.segments[i].duration();
    }
    EXPECT_NEAR(t, tr.duration(), 1e-12);
    EXPECT_TRUE(tr.sample(t).q.isApprox(w[3], 1e-12));
    EXPECT_TRUE(tr.start().isApprox(w[0]));
    EXPECT_TRUE(tr.end().isApprox(w[3]));
  }
}

TEST(Trajectory, BadRatesAreRefused) {
  JointRates r = rates();
  r.vmax[2] = 0;
  EXPECT_TRUE(ratesProblem(r).has_value());
  EXPECT_THROW(planSegment(Joints::Zero(), Joints::Ones(), Interpolation::QLQ, r), std::invalid_argument);
  r = rates();
  r.amax[4] = NAN;
  EXPECT_THROW(planSegment(Joints::Zero(), Joints::Ones(), Interpolation::Quintic, r), std::invalid_argument);
  EXPECT_EQ(parseInterpolation("qlq"), Interpolation::QLQ);
  EXPECT_FALSE(parseInterpolation("cubic").has_value());
}
