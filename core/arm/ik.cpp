#include "core/arm/ik.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace lcnp {

namespace {
constexpr double kPiIk = 3.14159265358979323846;

double wrapToPi(double a) {
  a = std::fmod(a + kPiIk, 2 * kPiIk);
  if (a <= 0) a += 2 * kPiIk;
  return a - kPiIk;
}

// Among q + 2πk, the copy within [qmin, qmax] nearest ref; nullopt when no copy fits.
std::optional<double> fitIntoTravel(double q, double qmin, double qmax, double ref) {
  std::optional<double> best;
  for (int k = -2; k <= 2; ++k) {
    double c = q + 2 * kPiIk * k;
    if (c < qmin - 1e-12 || c > qmax + 1e-12) continue;
    if (!best || std::abs(c - ref) < std::abs(*best - ref)) best = c;
  }
  return best;
}
} // namespace

std::string IkBranch::name() const {
  return std::string(right_arm ? "right" : "left") + "/" + (elbow_up ? "up" : "down") + "/" + (wrist_flip ? "flip" : "noflip");
}

std::optional<std::string> pumaGeometryProblem(const PumaModel& m) {
  const double tol = 1e-12;
  const double alpha[6] = {kPiIk / 2, 0, -kPiIk / 2, kPiIk / 2, -kPiIk / 2, 0};
  for (int i = 0; i < 6; ++i)
    if (std::abs(wrapToPi(m.links[i].alpha - alpha[i])) > tol)
      return "link " + std::to_string(i + 1) + " twist differs from the Puma's [pi/2, 0, -pi/2, pi/2, -pi/2, 0]";
  if (std::abs(m.links[0].a) > tol) return "a1 must be 0 for the closed-form Puma IK";
  if (std::abs(m.links[3].a) > tol || std::abs(m.links[4].a) > tol || std::abs(m.links[5].a) > tol)
    return "a4, a5, a6 must be 0 (spherical wrist)";
  if (std::abs(m.links[4].d) > tol) return "d5 must be 0 (spherical wrist)";
  if (!(m.links[1].a > 0)) return "a2 must be positive";
  return std::nullopt;
}

std::vector<IkSolution> inverseKinematics(const PumaModel& m, const Eigen::Isometry3d& T, const Joints& reference) {
  if (auto p = pumaGeometryProblem(m)) throw std::invalid_argument("inverseKinematics: " + *p);
  const auto& L = m.links;
  const double a2 = L[1].a, a3 = L[2].a, d4 = L[3].d, d6 = L[5].d;
  const double D = L[1].d + L[2].d;  // shoulder offset along the parallel axes z1, z2

  const Eigen::Isometry3d T06 = m.base.inverse() * T * m.tool.inverse();
  const Eigen::Matrix3d R06 = T06.linear();
  Eigen::Vector3d pw = T06.translation() - d6 * R06.col(2);  // wrist centre
  pw.z() -= L[0].d;

  std::vector<IkSolution> out;
  const double rho2 = pw.x() * pw.x() + pw.y() * pw.y();
  const double slack = 1e-12;
  if (rho2 < D * D - slack) return out;  // inside the cylinder the shoulder offset sweeps
  const double r = std::sqrt(std::max(0.0, rho2 - D * D));
  const double L3 = std::hypot(a3, d4), beta = std::atan2(d4, a3);

  for (int shoulder = 0; shoulder < 2; ++shoulder) {
    const bool right = shoulder == 0;
    const double x1 = right ? r : -r, y1 = pw.z();
    // px = c1 x1 + s1 D, py = s1 x1 - c1 D: the vector (x1, -D) turned by θ1.
    const double th1 = std::atan2(pw.y(), pw.x()) - std::atan2(-D, x1);
    const double K = (x1 * x1 + y1 * y1 - a2 * a2 - a3 * a3 - d4 * d4) / (2 * a2);
    const double cosg = K / L3;
    if (std::abs(cosg) > 1 + 1e-12) return {};  // wrist centre beyond reach (or within the dead zone)
    const double g = std::acos(std::clamp(cosg, -1.0, 1.0));
    for (int elbow = 0; elbow < 2; ++elbow) {
      const bool up = elbow == 0;
      // elbow up <=> x1 · sin(θ3 + β) < 0 (the elbow above the shoulder–wrist line along the reach)
      const double th3 = ((up == right) ? -g : g) - beta;
      const double c3 = std::cos(th3), s3 = std::sin(th3);
      const double wx = a2 + a3 * c3 - d4 * s3, wy = a3 * s3 + d4 * c3;
      const double th2 = std::atan2(y1, x1) - std::atan2(wy, wx);

      Joints th;
      th << th1, th2, th3, 0, 0, 0;
      Eigen::Matrix3d R03 = Eigen::Matrix3d::Identity();
      for (int i = 0; i < 3; ++i) R03 = R03 * dhTransform(L[i], th[i] - L[i].offset).linear();
      const Eigen::Matrix3d R36 = R03.transpose() * R06;
      // R36 = Rz(θ4) Ry(−θ5) Rz(θ6): R36(2,2) = c5, R36(0,2) = −c4 s5, R36(1,2) = −s4 s5.
      const double s5abs = std::hypot(R36(0, 2), R36(1, 2)), c5 = R36(2, 2);
      const bool singular = s5abs < 1e-10;
      for (int wrist = 0; wrist < 2; ++wrist) {
        const bool flip = wrist == 1;
        double th4, th5 = std::atan2(s5abs, c5);
        if (singular) {
          th4 = wrapToPi(reference[3] + L[3].offset + (flip ? kPiIk : 0.0));
        } else {
          th4 = std::atan2(-R36(1, 2), -R36(0, 2));
          if (flip) th4 = wrapToPi(th4 + kPiIk);
        }
        if (flip) th5 = -th5;
        th[3] = th4;
        th[4] = th5;
        // θ6 from what remains once frames 4 and 5 are known (exact also at the singularity).
        const Eigen::Matrix3d R05 = R03 * dhTransform(L[3], th4 - L[3].offset).linear() *
                                    dhTransform(L[4], th5 - L[4].offset).linear();
        const Eigen::Matrix3d M = R05.transpose() * R06;
        th[5] = std::atan2(M(1, 0), M(0, 0));

        IkSolution s;
        s.branch = {right, up, flip};
        s.wrist_singular = singular;
        s.within_limits = true;
        for (int i = 0; i < 6; ++i) {
          double q = wrapToPi(th[i] - L[i].offset);
          if (auto f = fitIntoTravel(q, L[i].qmin, L[i].qmax, reference[i])) {
            q = *f;
          } else {
            s.within_limits = false;
            // nearest copy to the reference anyway, so callers see a sensible angle
            q = reference[i] + wrapToPi(q - reference[i]);
          }
          s.q[i] = q;
        }
        out.push_back(s);
      }
    }
  }
  return out;
}

std::optional<IkSolution> nearestInverseKinematics(const PumaModel& m, const Eigen::Isometry3d& T,
                                                   const Joints& current, const Joints& weights) {
  std::optional<IkSolution> best;
  double bestD = 0;
  for (const IkSolution& s : inverseKinematics(m, T, current)) {
    if (!s.within_limits) continue;
    const double d = (weights.array() * (s.q - current).array().square()).sum();
    if (!best || d < bestD) {
      best = s;
      bestD = d;
    }
  }
  return best;
}

IkBranch branchOf(const PumaModel& m, const Joints& q) {
  const auto f = linkFrames(m, q);
  const Eigen::Isometry3d inv1 = f[1].inverse();
  const Eigen::Vector3d E = inv1 * f[2].translation();  // elbow axis, frame 1
  const Eigen::Vector3d W = inv1 * f[4].translation();  // wrist centre, frame 1
  IkBranch b;
  b.right_arm = W.x() >= 0;
  const double crossWE = W.x() * E.y() - W.y() * E.x();
  b.elbow_up = W.x() * crossWE > 0;
  b.wrist_flip = std::sin(q[4] + m.links[4].offset) < 0;
  return b;
}

double positionError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm();
}

double rotationError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

} // namespace lcnp
