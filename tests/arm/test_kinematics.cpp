// Forward kinematics of the Puma 560 against an independent DH chain and published values.
#include "core/arm/puma.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace lcnp;

namespace {
constexpr double kPiT = 3.14159265358979323846;

// Elementary homogeneous transforms, multiplied out in the standard-DH order Rz(θ) Tz(d) Tx(a) Rx(α).
Eigen::Matrix4d Rz(double t) {
  Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
  M(0, 0) = std::cos(t); M(0, 1) = -std::sin(t);
  M(1, 0) = std::sin(t); M(1, 1) = std::cos(t);
  return M;
}
Eigen::Matrix4d Rx(double t) {
  Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
  M(1, 1) = std::cos(t); M(1, 2) = -std::sin(t);
  M(2, 1) = std::sin(t); M(2, 2) = std::cos(t);
  return M;
}
Eigen::Matrix4d Tz(double d) { Eigen::Matrix4d M = Eigen::Matrix4d::Identity(); M(2, 3) = d; return M; }
Eigen::Matrix4d Tx(double a) { Eigen::Matrix4d M = Eigen::Matrix4d::Identity(); M(0, 3) = a; return M; }

// The mdl_puma560 table written out here, not read from the model, so a typo in either shows.
Eigen::Matrix4d handChain(const Joints& q) {
  const double a2 = 0.4318, a3 = 0.0203, d3 = 0.15005, d4 = 0.4318;
  return Rz(q[0]) * Rx(kPiT / 2) *
         Rz(q[1]) * Tx(a2) *
         Rz(q[2]) * Tz(d3) * Tx(a3) * Rx(-kPiT / 2) *
         Rz(q[3]) * Tz(d4) * Rx(kPiT / 2) *
         Rz(q[4]) * Rx(-kPiT / 2) *
         Rz(q[5]);
}

void expectSame(const Eigen::Isometry3d& T, const Eigen::Matrix4d& M, double tol) {
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(T.matrix()(r, c), M(r, c), tol) << "entry " << r << "," << c;
}
} // namespace

TEST(PumaFk, NamedConfigurationsMatchHandWrittenDhChain) {
  const PumaModel m = puma560();
  for (const Joints& q : {pumaQz(), pumaQr(), pumaQs(), pumaQn()}) expectSame(forwardKinematics(m, q), handChain(q), 1e-12);
}

TEST(PumaFk, RandomConfigurationsMatchHandWrittenDhChain) {
  const PumaModel m = puma560();
  std::srand(7);
  for (int k = 0; k < 200; ++k) {
    Joints q = Joints::Random() * kPiT;
    expectSame(forwardKinematics(m, q), handChain(q), 1e-12);
  }
}

// Closed forms of the four toolbox poses from the geometry (a2, a3, d3, d4).
TEST(PumaFk, NamedConfigurationsClosedForm) {
  const PumaModel m = puma560();
  const double a2 = 0.4318, a3 = 0.0203, d3 = 0.15005, d4 = 0.4318;
  // qz, the 'L' shape: upper arm along x, forearm up, tool frame aligned with the base.
  Eigen::Isometry3d T = forwardKinematics(m, pumaQz());
  EXPECT_TRUE(T.translation().isApprox(Eigen::Vector3d(a2 + a3, -d3, d4), 1e-12));
  EXPECT_TRUE(T.linear().isApprox(Eigen::Matrix3d::Identity(), 1e-12));
  // qr, ready: the arm straight up.
  T = forwardKinematics(m, pumaQr());
  EXPECT_TRUE(T.translation().isApprox(Eigen::Vector3d(a3, -d3, a2 + d4), 1e-12));
  EXPECT_TRUE(T.linear().isApprox(Eigen::Matrix3d::Identity(), 1e-12));
  // qs, stretched along x: the forearm points along x, so the tool z axis does too.
  T = forwardKinematics(m, pumaQs());
  EXPECT_NEAR(T.translation().x(), a2 + d4, 1e-12);
  EXPECT_NEAR(T.translation().y(), -d3, 1e-12);
  EXPECT_NEAR(T.translation().z(), -a3, 1e-12);
  EXPECT_TRUE(T.linear().col(2).isApprox(Eigen::Vector3d::UnitX(), 1e-12));
}

// Published values: P. Corke, "Robotics, Vision and Control" (Springer 2011), §7.2, prints
// p560.fkine(qz) = [1 0 0 0.4521; 0 1 0 -0.1500; 0 0 1 0.4318] and
// p560.fkine(qn) = [0 0 1 0.5963; 0 1 0 -0.1501; -1 0 0 -0.0144] (four decimals).
TEST(PumaFk, MatchesPublishedToolboxValues) {
  const PumaModel m = puma560();
  Eigen::Matrix4d qz, qn;
  qz << 1, 0, 0, 0.4521, 0, 1, 0, -0.1500, 0, 0, 1, 0.4318, 0, 0, 0, 1;
  qn << 0, 0, 1, 0.5963, 0, 1, 0, -0.1501, -1, 0, 0, -0.0144, 0, 0, 0, 1;
  expectSame(forwardKinematics(m, pumaQz()), qz, 6e-5);
  expectSame(forwardKinematics(m, pumaQn()), qn, 6e-5);
}

TEST(PumaFk, BaseAndToolTransformsCompose) {
  PumaModel m = puma560();
  m.base = Eigen::Translation3d(0, 0, kPuma560ShoulderHeight) * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ());
  m.tool = Eigen::Translation3d(0, 0, 0.15) * Eigen::Isometry3d::Identity();
  const Joints q = pumaQn();
  const Eigen::Isometry3d T = forwardKinematics(m, q);
  const Eigen::Matrix4d M = m.base.matrix() * handChain(q) * m.tool.matrix();
  expectSame(T, M, 1e-12);
  const auto frames = linkFrames(m, q);
  expectSame(frames[6] * m.tool, M, 1e-12);
  EXPECT_TRUE(frames[0].isApprox(m.base));
}

TEST(PumaLimits, WangChenTravelInDegrees) {
  const PumaModel m = puma560();
  const double lo[6] = {-160, -45, -225, -110, -100, -266}, hi[6] = {160, 225, 45, 170, 100, 266};
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(m.links[i].qmin * 180 / kPiT, lo[i], 1e-12);
    EXPECT_NEAR(m.links[i].qmax * 180 / kPiT, hi[i], 1e-12);
  }
  EXPECT_TRUE(withinLimits(m, pumaQz()));
  EXPECT_TRUE(withinLimits(m, pumaQr()));
  // The toolbox's qn has q3 = π, beyond the 45° upper stop; −π is the same arm within travel.
  EXPECT_EQ(firstJointOutsideLimits(m, pumaQn()), 2);
  Joints qn = pumaQn();
  qn[2] = -kPiT;
  EXPECT_TRUE(withinLimits(m, qn));
  Joints q = Joints::Zero();
  q[4] = 1.8;  // beyond 100°
  EXPECT_EQ(firstJointOutsideLimits(m, q), 4);
}

TEST(PumaRpy, ToolboxZyxConvention) {
  const Eigen::Matrix3d down = rpyToRotation(kPiT, 0, 0);
  EXPECT_TRUE(down.isApprox(Eigen::Vector3d(1, -1, -1).asDiagonal().toDenseMatrix(), 1e-12));
  const double r = 0.1, p = -0.4, y = 1.2;
  const Eigen::Matrix3d R = rpyToRotation(r, p, y);
  const Eigen::Matrix3d expect = Rz(y).topLeftCorner<3, 3>() *
                                 (Eigen::AngleAxisd(p, Eigen::Vector3d::UnitY()).toRotationMatrix()) *
                                 Rx(r).topLeftCorner<3, 3>();
  EXPECT_TRUE(R.isApprox(expect, 1e-12));
}
