// A push [x y dx dy] → the four waypoints of §5.3.1 → IK → joint trajectories, and the refusals.
#include "core/arm/controller.h"
#include "core/arm/push_motion.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace lcnp;

namespace {
constexpr double kPiT = 3.14159265358979323846;

Joints readyJoints() {  // the toolbox's qn with q3 within its travel
  Joints q;
  q << 0, kPiT / 4, -kPiT, 0, kPiT / 4, 0;
  return q;
}
Eigen::Vector3d tipOf(const PumaModel& m, const RigGeometry& g, const Joints& q) {
  const Eigen::Isometry3d F = forwardKinematics(m, q);
  return F.translation() + g.pusher_length * F.linear().col(2);
}
TableObject box(const std::string& id, double x0, double y0, double x1, double y1, double h) {
  return {id, Polygon{{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, {}}, h};
}
bool contains(const std::string& s, const std::string& what) { return s.find(what) != std::string::npos; }
} // namespace

TEST(PushMotion, FourWaypointsOfTheThesis) {
  RigGeometry g;
  g.table_yaw = 0.3;
  const double lmax = 0.04;
  const auto w = pushWaypoints(g, {0.1, 0.2}, {0.05, -0.03}, lmax);
  const double zp = g.table_origin.z(), L = g.pusher_length + g.clearance;
  // Flange heights z_p + L + l_max, z_p + L, z_p + L, z_p + L + l_max.
  EXPECT_NEAR(w[0].flange.translation().z(), zp + L + lmax, 1e-12);
  EXPECT_NEAR(w[1].flange.translation().z(), zp + L, 1e-12);
  EXPECT_NEAR(w[2].flange.translation().z(), zp + L, 1e-12);
  EXPECT_NEAR(w[3].flange.translation().z(), zp + L + lmax, 1e-12);
  // Over the start (1, 2) and over the end (3, 4), in the table frame.
  for (int i = 0; i < 4; ++i) {
    const Vec2 p = baseToTable(g, w[i].tip);
    const Vec2 expect = i < 2 ? Vec2{0.1, 0.2} : Vec2{0.15, 0.17};
    EXPECT_NEAR(p.x, expect.x, 1e-12);
    EXPECT_NEAR(p.y, expect.y, 1e-12);
    // A fixed orientation T_r with the pusher pointing down; the tip pusher_length below the flange.
    EXPECT_TRUE(w[i].flange.linear().col(2).isApprox(-Eigen::Vector3d::UnitZ(), 1e-12));
    EXPECT_TRUE(w[i].flange.linear().isApprox(w[0].flange.linear(), 1e-15));
    EXPECT_NEAR((w[i].flange.translation() - w[i].tip).z(), g.pusher_length, 1e-12);
  }
  // table frame ↔ base frame round trip
  const Vec2 q = baseToTable(g, tableToBase(g, {0.3, -0.1}, 0.0));
  EXPECT_NEAR(q.x, 0.3, 1e-12);
  EXPECT_NEAR(q.y, -0.1, 1e-12);
}

TEST(PushMotion, PipelineReachesEveryWaypointOnOneBranch) {
  const PumaModel m = puma560();
  const RigGeometry g;
  const std::vector<TableObject> objects = {box("block", 0.25, 0.15, 0.32, 0.25, 0.04)};
  for (Interpolation k : {Interpolation::Linear, Interpolation::QLQ, Interpolation::Quintic}) {
    PushPlanOptions opt;
    opt.interp = k;
    const Vec2 start{0.2, 0.2}, delta{0.12, 0.01};
    const PushPlan p = planPush(m, g, readyJoints(), start, delta, objects, opt);
    ASSERT_TRUE(p.ok) << interpolationName(k) << ": " << p.reason;
    EXPECT_NEAR(p.l_max, 0.04, 1e-15);  // the tallest object sets the approach height
    ASSERT_EQ(p.joints.size(), p.trajectory.segments.size() + 1);
    ASSERT_EQ(p.move.size(), p.trajectory.segments.size());
    EXPECT_TRUE(p.trajectory.start().isApprox(readyJoints()));
    // The last via point of each move puts the flange exactly on its waypoint.
    for (int w = 0; w < 4; ++w) {
      size_t last = 0;
      for (size_t i = 0; i < p.move.size(); ++i)
        if (p.move[i] == w) last = i + 1;
      ASSERT_GT(last, 0u) << "move " << w;
      const Eigen::Isometry3d F = forwardKinematics(m, p.joints[last]);
      EXPECT_LT(positionError(F, p.waypoints[w].flange), 1e-9) << "waypoint " << w;
      EXPECT_LT(rotationError(F, p.waypoints[w].flange), 1e-9) << "waypoint " << w;
    }
    // Moves are in order, every via point after the transit on the push's branch and within limits.
    for (size_t i = 1; i < p.move.size(); ++i) EXPECT_GE(p.move[i], p.move[i - 1]);
    for (size_t i = 1; i < p.joints.size(); ++i) {
      EXPECT_EQ(branchOf(m, p.joints[i]), p.branch);
      EXPECT_TRUE(withinLimits(m, p.joints[i]));
    }
    // Independent checks along the timed trajectory: straight moves, above the table, rates, push speed.
    const double T = p.duration(), dt = 2e-3;
    double dev = 0, low = INFINITY, push_speed = 0;
    double t0 = 0;
    for (size_t i = 0; i < p.trajectory.segments.size(); ++i) {
      const JointSegment& s = p.trajectory.segments[i];
      const Eigen::Vector3d A = tipOf(m, g, s.q0), B = tipOf(m, g, s.q1);
      Eigen::Vector3d prev = A;
      for (double t = dt; t <= s.duration(); t += dt) {
        const Eigen::Vector3d tip = tipOf(m, g, p.trajectory.sample(t0 + t).q);
        low = std::min(low, tip.z() - g.table_origin.z());
        if (p.move[i] > 0) {
          const Eigen::Vector3d ab = B - A;
          const double u = std::clamp((tip - A).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
          dev = std::max(dev, (A + u * ab - tip).norm());
        }
        if (p.move[i] == 2) push_speed = std::max(push_speed, (tip - prev).norm() / dt);
        prev = tip;
      }
      t0 += s.duration();
    }
    EXPECT_NEAR(t0, T, 1e-9);
    EXPECT_LE(dev, opt.max_deviation * 1.05) << interpolationName(k);
    EXPECT_GT(low, 0.0);
    EXPECT_LE(push_speed, opt.push_speed * 1.02) << interpolationName(k);
    EXPECT_GT(push_speed, opt.push_speed * 0.8) << "not needlessly slow";
    const RateUse u = rateUse(p.trajectory, opt.rate_limits, 1e-3);
    EXPECT_LE(u.velocity, 1 + 1e-9);
    if (k != Interpolation::Linear) {
      EXPECT_LE(u.acceleration, 1 + 1e-9);
    }
    // While pushing, the tip runs at the clearance height.
    for (size_t i = 0; i < p.move.size(); ++i)
      if (p.move[i] == 2) {
        EXPECT_NEAR(tipOf(m, g, p.joints[i + 1]).z() - g.table_origin.z(), g.clearance, 1e-9);
      }
  }
}

TEST(PushMotion, ControllerExecutesThePlan) {
  const PumaModel m = puma560();
  const RigGeometry g;
  const PushPlan p = planPush(m, g, readyJoints(), {0.1, 0.1}, {0.0, 0.1}, {});
  ASSERT_TRUE(p.ok) << p.reason;
  TrajectoryController c(m, readyJoints());
  ASSERT_FALSE(c.enqueue(p.trajectory).has_value());
  const double dt = 1.0 / kPumaControllerHz;
  int ticks = 0;
  for (double t = 0; t <= p.duration() + 2 * dt; t += dt, ++ticks) {
    const ControllerState st = c.tick(t);
    EXPECT_LT((st.setpoint.q - p.trajectory.sample(t).q).cwiseAbs().maxCoeff(), 1e-12);
  }
  EXPECT_TRUE(c.idle());
  const Eigen::Vector3d inTable = pusherTipInTable(m, g, c.last().setpoint.q);
  EXPECT_TRUE(inTable.isApprox(Eigen::Vector3d(0.1, 0.2, g.clearance + p.l_max), 1e-9)) << inTable.transpose();
  const Eigen::Vector3d tip = tipOf(m, g, c.last().setpoint.q);
  EXPECT_LT((tip - p.waypoints[3].tip).norm(), 1e-9);
  EXPECT_NEAR(ticks, p.duration() * kPumaControllerHz, 3);
}

TEST(PushMotion, SecondPushStartsFromTheFirstsEnd) {
  const PumaModel m = puma560();
  const RigGeometry g;
  const PushPlan a = planPush(m, g, readyJoints(), {0.1, 0.1}, {0.1, 0.0}, {});
  ASSERT_TRUE(a.ok) << a.reason;
  const PushPlan b = planPush(m, g, a.trajectory.end(), {0.3, 0.3}, {-0.1, 0.05}, {});
  ASSERT_TRUE(b.ok) << b.reason;
  EXPECT_TRUE(b.trajectory.start().isApprox(a.trajectory.end()));
  // From above the table at l_max, the transit is a straight Cartesian move too.
  EXPECT_LE(b.max_deviation, PushPlanOptions{}.max_deviation);
}

TEST(PushMotion, RefusesDescentOverAnObject) {
  const PumaModel m = puma560();
  const RigGeometry g;
  const std::vector<TableObject> objects = {box("peg", 0.15, 0.15, 0.25, 0.25, 0.03)};
  PushPlan p = planPush(m, g, readyJoints(), {0.2, 0.2}, {0.05, 0}, objects);
  EXPECT_FALSE(p.ok);
  EXPECT_TRUE(contains(p.reason, "descent point")) << p.reason;
  EXPECT_TRUE(contains(p.reason, "'peg'")) << p.reason;
  // Just outside the polygon but within the pusher radius.
  p = planPush(m, g, readyJoints(), {0.1485, 0.2}, {0.05, 0}, objects);
  EXPECT_FALSE(p.ok);
  EXPECT_TRUE(contains(p.reason, "pusher radius")) << p.reason;
  // Clear of it: accepted, even though the push then runs into the object (that is the point).
  p = planPush(m, g, readyJoints(), {0.13, 0.2}, {0.05, 0}, objects);
  EXPECT_TRUE(p.ok) << p.reason;
}

TEST(PushMotion, RefusesOutsideWorkspaceReachAndLimits) {
  const PumaModel m = puma560();
  RigGeometry g;
  PushPlan p = planPush(m, g, readyJoints(), {0.1, 0.1}, {0.5, 0}, {});
  EXPECT_FALSE(p.ok);
  EXPECT_TRUE(contains(p.reason, "push end")) << p.reason;
  p = planPush(m, g, readyJoints(), {-0.01, 0.1}, {0.05, 0}, {});
  EXPECT_TRUE(contains(p.reason, "push start")) << p.reason;
  p = planPush(m, g, readyJoints(), {0.1, 0.1}, {0, 0}, {});
  EXPECT_TRUE(contains(p.reason, "zero length")) << p.reason;
  // The table moved beyond the arm's reach.
  g.table_origin.x() = 1.2;
  p = planPush(m, g, readyJoints(), {0.1, 0.1}, {0.05, 0}, {});
  EXPECT_FALSE(p.ok);
  EXPECT_TRUE(contains(p.reason, "out of the arm's reach")) << p.reason;
  // A table raised high near the base: reachable, but with the pusher pointing down the wrist
  // would need q5 beyond ±100° (or the elbow beyond its stops) on every branch.
  g = RigGeometry{};
  g.table_origin << 0.25, -0.23, 0.45;
  p = planPush(m, g, readyJoints(), {0.05, 0.08}, {0.02, 0}, {});
  EXPECT_FALSE(p.ok);
  EXPECT_TRUE(contains(p.reason, "waypoint 1")) << p.reason;
  EXPECT_TRUE(contains(p.reason, "joint limits")) << p.reason;
  // Current joints outside their travel.
  Joints q = readyJoints();
  q[4] = 2.0;
  p = planPush(m, RigGeometry{}, q, {0.1, 0.1}, {0.05, 0}, {});
  EXPECT_TRUE(contains(p.reason, "current joint 5")) << p.reason;
}

TEST(PushMotion, RefusesRatesAboveTheLimits) {
  PushPlanOptions opt;
  opt.rates.vmax[1] = 3.0;
  PushPlan p = planPush(puma560(), RigGeometry{}, readyJoints(), {0.1, 0.1}, {0.05, 0}, {}, opt);
  EXPECT_FALSE(p.ok);
  EXPECT_TRUE(contains(p.reason, "joint 2 velocity")) << p.reason;
  opt = PushPlanOptions{};
  opt.rates.amax[5] = -1;
  p = planPush(puma560(), RigGeometry{}, readyJoints(), {0.1, 0.1}, {0.05, 0}, {}, opt);
  EXPECT_TRUE(contains(p.reason, "joint 6 acceleration")) << p.reason;
  opt = PushPlanOptions{};
  opt.push_speed = 0;
  p = planPush(puma560(), RigGeometry{}, readyJoints(), {0.1, 0.1}, {0.05, 0}, {}, opt);
  EXPECT_TRUE(contains(p.reason, "push speed")) << p.reason;
}

TEST(PushMotion, RefusesAPathThatStraysFromTheStraightMove) {
  PushPlanOptions opt;
  opt.max_deviation = 1e-6;
  opt.max_split_depth = 1;
  const PushPlan p = planPush(puma560(), RigGeometry{}, readyJoints(), {0.05, 0.05}, {0.35, 0.3}, {}, opt);
  EXPECT_FALSE(p.ok);
  EXPECT_TRUE(contains(p.reason, "strays")) << p.reason;
}

namespace {
// Joints with the pusher tip at `xy` (table frame), `h` above the table, pointing down.
Joints tipAt(const PumaModel& m, const RigGeometry& g, Vec2 xy, double h) {
  Eigen::Isometry3d F = Eigen::Isometry3d::Identity();
  F.linear() = g.tool_rotation;
  F.translation() = tableToBase(g, xy, h) - g.pusher_length * g.tool_rotation.col(2);
  auto s = nearestInverseKinematics(m, F, readyJoints());
  EXPECT_TRUE(s.has_value());
  return s ? s->q : Joints::Zero();
}
} // namespace

TEST(PushMotion, LowStartRisesBeforeTheTransit) {
  // The arm starts low beyond a wall; a straight transit to the start would cut through the wall,
  // so the plan first rises straight up to the approach height, then crosses above it.
  const PumaModel m = puma560();
  const RigGeometry g;
  const std::vector<TableObject> objects = {box("wall", 0.25, 0.0, 0.30, 0.45, 0.05)};
  const Joints low = tipAt(m, g, {0.40, 0.2}, g.clearance);
  const PushPlan p = planPush(m, g, low, {0.1, 0.2}, {0.05, 0.0}, objects);
  ASSERT_TRUE(p.ok) << p.reason;
  const double safe = g.clearance + p.l_max;
  for (size_t i = 0; i < p.trajectory.segments.size(); ++i) {
    if (p.move[i] != 0) continue;
    const JointSegment& s = p.trajectory.segments[i];
    for (int k = 0; k <= 100; ++k) {
      const Eigen::Vector3d tip = tipOf(m, g, s.sample(s.duration() * k / 100).q);
      const Vec2 xy = baseToTable(g, tip);
      const double h = tip.z() - g.table_origin.z();
      if (xy.x > 0.25 - 0.001 && xy.x < 0.30 + 0.001) {
        EXPECT_GT(h, 0.05) << "over the wall, too low";
      }
      if (h < safe - p.max_deviation - 1e-9) {
        EXPECT_NEAR(xy.x, 0.40, p.max_deviation + 1e-9) << "rises straight up first";
      }
    }
  }
}

TEST(PushMotion, RefusesAStartInsideAnObject) {
  const PumaModel m = puma560();
  const RigGeometry g;
  const std::vector<TableObject> objects = {box("crate", 0.35, 0.15, 0.45, 0.25, 0.05)};
  const PushPlan p = planPush(m, g, tipAt(m, g, {0.40, 0.2}, 0.02), {0.1, 0.2}, {0.05, 0.0}, objects);
  EXPECT_FALSE(p.ok);
  EXPECT_TRUE(contains(p.reason, "starts inside object 'crate'")) << p.reason;
}

TEST(PushMotion, BadRigGeometryIsRefused) {
  RigGeometry g;
  g.pusher_length = -0.1;
  PushPlan p = planPush(puma560(), g, readyJoints(), {0.1, 0.1}, {0.05, 0}, {});
  EXPECT_TRUE(contains(p.reason, "pusher length")) << p.reason;
  g = RigGeometry{};
  g.tool_rotation(0, 0) = 2;
  p = planPush(puma560(), g, readyJoints(), {0.1, 0.1}, {0.05, 0}, {});
  EXPECT_TRUE(contains(p.reason, "rotation")) << p.reason;
}

TEST(PushMotion, ChecksTheWholeRodNotOnlyTheTip) {
  // At qn the pusher points sideways: its tip is off the table but the flange stands over a tall
  // object lower than its top. The rod check sees it; a tip-only check would not.
  const PumaModel m = puma560();
  const RigGeometry g;
  const Vec2 flangeXY = baseToTable(g, forwardKinematics(m, readyJoints()).translation());
  const std::vector<TableObject> objects = {box("tower", flangeXY.x - 0.05, flangeXY.y - 0.05, flangeXY.x + 0.05, flangeXY.y + 0.05, 0.3)};
  const PushPlan p = planPush(m, g, readyJoints(), {0.1, 0.1}, {0.05, 0.0}, objects);
  EXPECT_FALSE(p.ok);
  EXPECT_TRUE(contains(p.reason, "'tower'")) << p.reason;
  EXPECT_TRUE(contains(p.reason, "flange") || contains(p.reason, "rod")) << p.reason;
}

TEST(PushMotion, DefaultRigReachesTheWholeWorkspace) {
  // Pushes of 3 cm in four directions from a 7 × 7 grid over the 18 in workspace, chained as the
  // engine would run them (each from where the last one left the arm): all are planned.
  const PumaModel m = puma560();
  const RigGeometry g;
  Joints current = readyJoints();
  int planned = 0;
  for (int i = 0; i <= 6; ++i)
    for (int j = 0; j <= 6; ++j)
      for (int d = 0; d < 4; ++d) {
        const Vec2 s{g.workspace.xmax * i / 6, g.workspace.ymax * j / 6};
        const Vec2 delta{0.03 * std::cos(d * kPiT / 2 + 0.4), 0.03 * std::sin(d * kPiT / 2 + 0.4)};
        if (!g.workspace.contains(s + delta)) continue;
        const PushPlan p = planPush(m, g, current, s, delta, {});
        ASSERT_TRUE(p.ok) << "push from (" << s.x << ", " << s.y << "): " << p.reason;
        current = p.trajectory.end();
        ++planned;
      }
  EXPECT_GT(planned, 100);
}
