// The 35 Hz trajectory controller: a command queue ticked by a fake clock, and a real thread.
#include "core/arm/controller.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>

using namespace lcnp;

namespace {
Joints J(double a, double b, double c, double d, double e, double f) {
  Joints q;
  q << a, b, c, d, e, f;
  return q;
}
const Joints kStart = J(0, 0.8, -2.4, 0, 0.6, 0);
} // namespace

TEST(Controller, FakeClockFollowsQueuedSegmentsWithoutGaps) {
  TrajectoryController c(puma560(), kStart);
  const Joints a = J(0.3, 0.9, -2.2, 0.4, 0.5, 0.2), b = J(-0.2, 0.7, -2.6, 0.1, 0.9, -0.5);
  ASSERT_FALSE(c.enqueue({a, Interpolation::QLQ, 1.0}).has_value());
  ASSERT_FALSE(c.enqueue({b, Interpolation::Quintic, 1.0}).has_value());
  const JointSegment s1 = planSegment(kStart, a, Interpolation::QLQ, pumaDefaultRates());
  const JointSegment s2 = planSegment(a, b, Interpolation::Quintic, pumaDefaultRates());
  const double t0 = 10.0, dt = 1.0 / kPumaControllerHz;  // the fake clock starts anywhere
  int k = 0;
  for (; k * dt <= s1.duration() + s2.duration() + 2 * dt; ++k) {
    const double now = t0 + k * dt;
    const ControllerState st = c.tick(now);
    const double t = now - t0;
    const Joints expect = t <= s1.duration() ? s1.sample(t).q : s2.sample(t - s1.duration()).q;
    EXPECT_LT((st.setpoint.q - expect).cwiseAbs().maxCoeff(), 1e-12) << "tick " << k;
    EXPECT_EQ(st.ticks, uint64_t(k + 1));
  }
  EXPECT_TRUE(c.idle());
  EXPECT_TRUE(c.last().setpoint.q.isApprox(b, 1e-15));
  EXPECT_FALSE(c.last().moving);
  EXPECT_TRUE(c.queuedTarget().isApprox(b));
}

TEST(Controller, StartsIdleCommandAtTheTickItArrives) {
  TrajectoryController c(puma560(), kStart);
  for (int k = 0; k < 5; ++k) EXPECT_TRUE(c.tick(k * 0.02857).setpoint.q.isApprox(kStart));
  const Joints a = J(0.1, 0.8, -2.4, 0, 0.6, 0);
  ASSERT_FALSE(c.enqueue({a, Interpolation::Linear, 0.5}).has_value());
  // speed 0.5 halves the rates: 0.1 rad on joint 1 at 0.5 rad/s → 0.2 s
  ControllerState st = c.tick(1.0);
  EXPECT_TRUE(st.moving);
  EXPECT_TRUE(st.setpoint.q.isApprox(kStart));
  st = c.tick(1.1);
  EXPECT_NEAR(st.setpoint.q[0], 0.05, 1e-12);
  EXPECT_NEAR(st.setpoint.qd[0], 0.5, 1e-12);
  st = c.tick(1.2 + 1e-9);
  EXPECT_TRUE(st.setpoint.q.isApprox(a, 1e-15));
  EXPECT_TRUE(c.idle());
}

TEST(Controller, RefusesBadCommandsWithReasons) {
  TrajectoryController c(puma560(), kStart);
  Joints bad = kStart;
  bad[2] = 1.0;  // joint 3 travel ends at 45°
  auto r = c.enqueue({bad});
  ASSERT_TRUE(r.has_value());
  EXPECT_NE(r->find("joint 3"), std::string::npos) << *r;
  r = c.enqueue({kStart, Interpolation::QLQ, 0.0});
  ASSERT_TRUE(r.has_value());
  EXPECT_NE(r->find("speed"), std::string::npos);
  Joints nan = kStart;
  nan[1] = NAN;
  EXPECT_TRUE(c.enqueue({nan}).has_value());
  EXPECT_TRUE(c.idle());  // nothing was queued
  // A trajectory that does not start where the queue ends, or is too fast, is refused.
  JointTrajectory tr = planThrough({J(0.2, 0.8, -2.4, 0, 0.6, 0), kStart}, Interpolation::QLQ, pumaDefaultRates());
  EXPECT_TRUE(c.enqueue(tr).has_value());
  JointRates fast = pumaDefaultRates();
  fast.vmax *= 3;
  fast.amax *= 9;
  tr = planThrough({kStart, J(1.0, 0.8, -2.4, 0, 0.6, 0)}, Interpolation::QLQ, fast);
  r = c.enqueue(tr);
  ASSERT_TRUE(r.has_value());
  EXPECT_NE(r->find("rates"), std::string::npos);
  tr = planThrough({kStart, J(1.0, 0.8, -2.4, 0, 0.6, 0)}, Interpolation::QLQ, pumaDefaultRates());
  EXPECT_FALSE(c.enqueue(tr).has_value());
  EXPECT_THROW(TrajectoryController(puma560(), bad), std::invalid_argument);
}

TEST(Controller, AbortHoldsAndClearQueueFinishesActive) {
  TrajectoryController c(puma560(), kStart);
  const Joints a = J(0.5, 0.8, -2.4, 0, 0.6, 0), b = J(0.5, 1.0, -2.4, 0, 0.6, 0);
  c.enqueue({a});
  c.enqueue({b});
  c.tick(0);
  c.tick(0.3);
  c.clearQueue();
  EXPECT_TRUE(c.queuedTarget().isApprox(a));
  for (int k = 0; k < 200; ++k) c.tick(0.3 + k * 0.05);
  EXPECT_TRUE(c.last().setpoint.q.isApprox(a, 1e-15));  // the active move finished, b was dropped
  c.enqueue({b});
  c.tick(20.0);
  const ControllerState mid = c.tick(20.2);
  c.abort();
  EXPECT_TRUE(c.idle());
  for (int k = 1; k < 5; ++k) EXPECT_TRUE(c.tick(20.2 + k * 0.03).setpoint.q.isApprox(mid.setpoint.q, 1e-15));
}

// The real period over about one second on a real thread (the thesis's controller: 35 Hz).
TEST(Controller, RealThreadTicksAt35Hz) {
  TrajectoryController c(puma560(), kStart);
  std::atomic<int> received{0};
  ControllerThread th(c, [&](const ControllerState&) { ++received; });
  c.enqueue({J(0.4, 0.9, -2.3, 0.2, 0.5, 0.1), Interpolation::Quintic, 1.0});
  th.start();
  std::this_thread::sleep_for(std::chrono::milliseconds(1050));
  th.stop();
  const TickStats s = th.stats();
  std::printf("  35 Hz controller: %zu ticks, mean period %.3f ms (nominal %.3f), jitter (stddev) %.3f ms, "
              "worst |error| %.3f ms, min %.3f max %.3f ms\n",
              s.ticks, s.mean_period * 1e3, 1e3 / kPumaControllerHz, s.stddev * 1e3, s.max_abs_error * 1e3,
              s.min_period * 1e3, s.max_period * 1e3);
  EXPECT_GE(s.ticks, 30u);
  EXPECT_EQ(received.load(), int(s.ticks));
  EXPECT_NEAR(s.mean_period, 1.0 / kPumaControllerHz, 0.05 / kPumaControllerHz);
  EXPECT_FALSE(th.running());
}

TEST(Controller, WaitIdleReturnsWhenTheMotionEnds) {
  TrajectoryController c(puma560(), kStart);
  ControllerThread th(c);
  th.start();
  c.enqueue({J(0.05, 0.8, -2.4, 0, 0.6, 0), Interpolation::QLQ, 1.0});  // ≈ 0.32 s
  EXPECT_TRUE(c.waitIdle(std::chrono::milliseconds(3000)));
  th.stop();
  EXPECT_TRUE(c.last().setpoint.q.isApprox(J(0.05, 0.8, -2.4, 0, 0.6, 0), 1e-12));
}

TEST(Controller, TickStatsOfKnownTimes) {
  const TickStats s = tickStats({0.0, 0.03, 0.05, 0.08}, 0.025);
  EXPECT_EQ(s.ticks, 4u);
  EXPECT_NEAR(s.mean_period, 0.08 / 3, 1e-15);
  EXPECT_NEAR(s.min_period, 0.02, 1e-15);
  EXPECT_NEAR(s.max_period, 0.03, 1e-15);
  EXPECT_NEAR(s.max_abs_error, 0.005, 1e-15);
  const double m = 0.08 / 3;
  EXPECT_NEAR(s.stddev, std::sqrt(((0.03 - m) * (0.03 - m) * 2 + (0.02 - m) * (0.02 - m)) / 3), 1e-12);
}
