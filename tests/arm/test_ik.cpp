// Closed-form IK of the Puma 560: all 8 branches round-trip through FK, flags agree with geometry.
#include "core/arm/ik.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

using namespace lcnp;

namespace {
constexpr double kPiT = 3.14159265358979323846;

double angleDiff(double a, double b) { return std::abs(std::remainder(a - b, 2 * kPiT)); }
bool sameJoints(const Joints& a, const Joints& b, double tol) {
  for (int i = 0; i < 6; ++i)
    if (angleDiff(a[i], b[i]) > tol) return false;
  return true;
}

// Away from the three singularities, where the branches are distinct and well conditioned.
bool wellConditioned(const PumaModel& m, const Joints& q) {
  if (std::abs(std::sin(q[4])) < 1e-2) return false;                        // wrist
  const double beta = std::atan2(m.links[3].d, m.links[2].a);
  if (std::abs(std::sin(q[2] + beta)) < 1e-2) return false;                 // elbow stretched/folded
  const auto f = linkFrames(m, q);
  const Eigen::Vector3d w = f[1].inverse() * f[4].translation();
  return std::abs(w.x()) > 1e-2;                                            // shoulder over its axis
}

void roundTrip(const PumaModel& m, int trials, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(-kPiT, kPiT);
  int tested = 0;
  double worstPos = 0, worstRot = 0;
  while (tested < trials) {
    Joints q;
    for (int i = 0; i < 6; ++i) q[i] = U(rng);
    if (!wellConditioned(m, q)) continue;
    ++tested;
    const Eigen::Isometry3d T = forwardKinematics(m, q);
    const auto sols = inverseKinematics(m, T);
    ASSERT_EQ(sols.size(), 8u) << "q = " << q.transpose();
    std::set<int> branches;
    bool foundOriginal = false;
    for (const IkSolution& s : sols) {
      const Eigen::Isometry3d back = forwardKinematics(m, s.q);
      worstPos = std::max(worstPos, positionError(back, T));
      worstRot = std::max(worstRot, rotationError(back, T));
      EXPECT_LT(positionError(back, T), 1e-9) << s.branch.name();
      EXPECT_LT(rotationError(back, T), 1e-9) << s.branch.name();
      EXPECT_EQ(s.branch, branchOf(m, s.q)) << "declared " << s.branch.name() << ", geometry says " << branchOf(m, s.q).name();
      EXPECT_EQ(s.within_limits, withinLimits(m, s.q));
      branches.insert(s.branch.index());
      if (sameJoints(s.q, q, 1e-7)) {
        foundOriginal = true;
        EXPECT_EQ(s.branch, branchOf(m, q));
      }
    }
    EXPECT_EQ(branches.size(), 8u);
    EXPECT_TRUE(foundOriginal) << "q = " << q.transpose();
    if (::testing::Test::HasFailure()) return;
  }
  std::printf("  IK round trip over %d poses x 8 branches: worst position %.2e m, rotation %.2e rad\n", trials, worstPos, worstRot);
}
} // namespace

TEST(PumaIk, RoundTripAllEightBranches) { roundTrip(puma560(), 3000, 1); }

TEST(PumaIk, RoundTripWithBaseToolAndWristOffset) {
  PumaModel m = puma560();
  m.links[0].d = kPuma560ShoulderHeight;  // the Python toolbox's variant: frame 0 on the mounting surface
  m.links[5].d = 0.05625;                 // a flange offset
  m.links[1].offset = 0.1;                // joint offsets are honoured
  m.base = Eigen::Translation3d(0.2, -0.1, 0.05) * Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.2, 0.1, 1).normalized());
  m.tool = Eigen::Translation3d(0.01, 0, 0.15) * Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX());
  roundTrip(m, 1000, 2);
}

TEST(PumaIk, NamedBranchesAtToolboxPoses) {
  const PumaModel m = puma560();
  // qz: upper arm forward, forearm up — elbow below the shoulder–wrist line; qn: elbow above.
  EXPECT_EQ(branchOf(m, pumaQz()).name(), "right/down/noflip");
  EXPECT_EQ(branchOf(m, pumaQn()).name(), "right/up/noflip");
  Joints q = pumaQn();
  q[4] = -q[4];
  EXPECT_TRUE(branchOf(m, q).wrist_flip);
}

TEST(PumaIk, WristSingularityStillExact) {
  const PumaModel m = puma560();
  Joints q;
  q << 0.3, 0.6, -2.5, 0.4, 0.0, -0.2;
  const Eigen::Isometry3d T = forwardKinematics(m, q);
  Joints ref = Joints::Zero();
  ref[3] = 0.25;
  const auto sols = inverseKinematics(m, T, ref);
  ASSERT_EQ(sols.size(), 8u);
  const IkBranch b = branchOf(m, q);
  int singular = 0;
  for (const IkSolution& s : sols) {
    // Only the two wrist solutions of the original shoulder/elbow pair have q5 = 0.
    const bool samePair = s.branch.right_arm == b.right_arm && s.branch.elbow_up == b.elbow_up;
    EXPECT_EQ(s.wrist_singular, samePair);
    singular += s.wrist_singular;
    EXPECT_LT(positionError(forwardKinematics(m, s.q), T), 1e-9);
    EXPECT_LT(rotationError(forwardKinematics(m, s.q), T), 1e-9);
    // q4 is kept at the reference on the no-flip branch: only q4 + q6 is determined.
    if (samePair && !s.branch.wrist_flip) {
      EXPECT_NEAR(s.q[3], 0.25, 1e-12);
      EXPECT_NEAR(std::remainder(s.q[3] + s.q[5] - (q[3] + q[5]), 2 * kPiT), 0, 1e-9);
    }
  }
  EXPECT_EQ(singular, 2);
}

TEST(PumaIk, UnreachablePosesHaveNoSolution) {
  const PumaModel m = puma560();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() << 1.2, 0.3, 0.2;  // beyond a2 + sqrt(a3² + d4²) from the shoulder
  EXPECT_TRUE(inverseKinematics(m, T).empty());
  T.translation() << 0.05, 0.0, 0.3;  // inside the cylinder of radius d3 about joint 1
  EXPECT_TRUE(inverseKinematics(m, T).empty());
  EXPECT_FALSE(nearestInverseKinematics(m, T, Joints::Zero()).has_value());
}

TEST(PumaIk, NearestChoosesTheCurrentBranch) {
  const PumaModel m = puma560();
  std::mt19937_64 rng(3);
  int checked = 0;
  for (int k = 0; k < 2000 && checked < 300; ++k) {
    Joints q;
    for (int i = 0; i < 6; ++i) q[i] = std::uniform_real_distribution<double>(m.links[i].qmin, m.links[i].qmax)(rng);
    if (!wellConditioned(m, q)) continue;
    const Eigen::Isometry3d T = forwardKinematics(m, q);
    // Every solution within limits, used as the current joints (slightly off), is chosen back.
    for (const IkSolution& s : inverseKinematics(m, T, q)) {
      if (!s.within_limits) continue;
      Joints current = s.q;
      current.array() += 1e-3;
      if (!withinLimits(m, current)) continue;
      auto n = nearestInverseKinematics(m, T, current);
      ASSERT_TRUE(n.has_value());
      EXPECT_EQ(n->branch, s.branch);
      EXPECT_LT((n->q - s.q).cwiseAbs().maxCoeff(), 1e-7);
      ++checked;
    }
  }
  EXPECT_GT(checked, 200);
}

TEST(PumaIk, NearestUsesTheTwoPiCopyWithinTravel) {
  const PumaModel m = puma560();
  Joints q;
  q << 0.2, 0.7, -2.6, 0.3, 0.8, 4.0;  // q6 = 4 rad lies within ±266°, and so does 4 − 2π
  const Eigen::Isometry3d T = forwardKinematics(m, q);
  auto a = nearestInverseKinematics(m, T, q);
  ASSERT_TRUE(a.has_value());
  EXPECT_NEAR(a->q[5], 4.0, 1e-9);
  Joints other = q;
  other[5] = 4.0 - 2 * kPiT;
  auto b = nearestInverseKinematics(m, T, other);
  ASSERT_TRUE(b.has_value());
  EXPECT_NEAR(b->q[5], 4.0 - 2 * kPiT, 1e-9);
}

TEST(PumaIk, WithinLimitsFlagAgreesWithLimits) {
  const PumaModel m = puma560();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() << 0.5, 0.1, -0.05;
  T.linear() = rpyToRotation(kPiT, 0, 0);
  int inside = 0;
  for (const IkSolution& s : inverseKinematics(m, T)) {
    EXPECT_EQ(s.within_limits, withinLimits(m, s.q));
    inside += s.within_limits;
  }
  EXPECT_GE(inside, 1);
  EXPECT_LT(inside, 8);
}

TEST(PumaIk, RejectsNonPumaGeometry) {
  PumaModel m = puma560();
  m.links[2].alpha = 0.3;
  EXPECT_TRUE(pumaGeometryProblem(m).has_value());
  EXPECT_THROW(inverseKinematics(m, Eigen::Isometry3d::Identity()), std::invalid_argument);
  EXPECT_FALSE(pumaGeometryProblem(puma560()).has_value());
}
