#include "core/arm/puma.h"

#include <cmath>

namespace lcnp {

namespace {
constexpr double kPiArm = 3.14159265358979323846;
constexpr double kDeg = kPiArm / 180.0;
}

PumaModel puma560() {
  PumaModel m;
  m.name = "Puma 560 (Corke RTB mdl_puma560, 8/95)";
  //          a        alpha        d        offset  qmin          qmax
  m.links[0] = {0.0,    kPiArm / 2,  0.0,     0, -160 * kDeg, 160 * kDeg};
  m.links[1] = {0.4318, 0.0,         0.0,     0, -45 * kDeg,  225 * kDeg};
  m.links[2] = {0.0203, -kPiArm / 2, 0.15005, 0, -225 * kDeg, 45 * kDeg};
  m.links[3] = {0.0,    kPiArm / 2,  0.4318,  0, -110 * kDeg, 170 * kDeg};
  m.links[4] = {0.0,    -kPiArm / 2, 0.0,     0, -100 * kDeg, 100 * kDeg};
  m.links[5] = {0.0,    0.0,         0.0,     0, -266 * kDeg, 266 * kDeg};
  return m;
}

Joints pumaQz() { return Joints::Zero(); }
Joints pumaQr() { Joints q; q << 0, kPiArm / 2, -kPiArm / 2, 0, 0, 0; return q; }
Joints pumaQs() { Joints q; q << 0, 0, -kPiArm / 2, 0, 0, 0; return q; }
Joints pumaQn() { Joints q; q << 0, kPiArm / 4, kPiArm, 0, kPiArm / 4, 0; return q; }

Eigen::Isometry3d dhTransform(const DHLink& l, double q) {
  // Written out rather than composed from four transforms: FK runs inside IK checks and samplers.
  const double th = q + l.offset;
  const double ct = std::cos(th), st = std::sin(th), ca = std::cos(l.alpha), sa = std::sin(l.alpha);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() << ct, -st * ca, st * sa,
                st, ct * ca, -ct * sa,
                0, sa, ca;
  T.translation() << l.a * ct, l.a * st, l.d;
  return T;
}

std::array<Eigen::Isometry3d, 7> linkFrames(const PumaModel& m, const Joints& q) {
  std::array<Eigen::Isometry3d, 7> f;
  f[0] = m.base;
  for (int i = 0; i < 6; ++i) f[i + 1] = f[i] * dhTransform(m.links[i], q[i]);
  return f;
}

Eigen::Isometry3d forwardKinematics(const PumaModel& m, const Joints& q) {
  Eigen::Isometry3d T = m.base;
  for (int i = 0; i < 6; ++i) T = T * dhTransform(m.links[i], q[i]);
  return T * m.tool;
}

int firstJointOutsideLimits(const PumaModel& m, const Joints& q, double tol) {
  for (int i = 0; i < 6; ++i)
    if (!(q[i] >= m.links[i].qmin - tol && q[i] <= m.links[i].qmax + tol)) return i;
  return -1;
}

bool withinLimits(const PumaModel& m, const Joints& q, double tol) { return firstJointOutsideLimits(m, q, tol) < 0; }

Eigen::Matrix3d rpyToRotation(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

} // namespace lcnp
