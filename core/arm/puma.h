#pragma once
// Kinematics of the Puma 560 family (thesis §5.2: the rig used a Puma 600, the same six-axis
// geometry) in standard Denavit–Hartenberg form: link i goes from frame i-1 to frame i by
// Rz(q_i + offset_i) · Tz(d_i) · Tx(a_i) · Rx(alpha_i).
#include <Eigen/Geometry>

#include <array>
#include <string>

namespace lcnp {

using Joints = Eigen::Matrix<double, 6, 1>;

/// One standard-DH link with its joint's travel.
struct DHLink {
  double a = 0, alpha = 0, d = 0, offset = 0;
  double qmin = -3.14159265358979323846, qmax = 3.14159265358979323846;  // radians
};

/// The arm: a Puma-560-type geometry (the closed-form IK relies on it: a1 = 0, alpha = [π/2, 0,
/// −π/2, π/2, −π/2, 0], a4 = a5 = a6 = 0, d2 = d5 = 0) plus base and tool transforms.
struct PumaModel {
  std::string name;
  std::array<DHLink, 6> links;
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();  // world → frame 0
  Eigen::Isometry3d tool = Eigen::Isometry3d::Identity();  // frame 6 → tool point
};

/// The Puma 560 of Peter Corke's Robotics Toolbox for MATLAB, models/mdl_puma560.m ("params of
/// 8/95", from Corke & Armstrong-Hélouvry, "A search for consensus among model parameters reported
/// for the PUMA 560 robot", ICRA 1994): a2 = 0.4318, a3 = 0.0203, d3 = 0.15005, d4 = 0.4318 m,
/// alpha = [π/2, 0, −π/2, π/2, −π/2, 0], d1 = 0 (frame 0 on the shoulder axis).
/// Joint limits as in that file, from Wang & Chen, "A combined optimization method for solving the
/// inverse kinematics problem", IEEE Trans. RA 7(4), 1991: [−160, 160], [−45, 225], [−225, 45],
/// [−110, 170], [−100, 100], [−266, 266] degrees. Base and tool are identity.
PumaModel puma560();

/// Height of the shoulder axis above the arm's mounting surface, metres (the Python Robotics
/// Toolbox's Puma560: `base = 0.672 # from mounting surface to shoulder axis`).
constexpr double kPuma560ShoulderHeight = 0.672;

/// The toolbox's named configurations (radians): qz zero ('L' shape), qr ready (arm up),
/// qs stretched along x, qn nominal table-top pose.
Joints pumaQz();
Joints pumaQr();
Joints pumaQs();
Joints pumaQn();

/// The DH transform of one link at joint angle q.
Eigen::Isometry3d dhTransform(const DHLink& link, double q);
/// Forward kinematics: base · A1 … A6 · tool (the tool point's pose in the world frame).
Eigen::Isometry3d forwardKinematics(const PumaModel& m, const Joints& q);
/// Frames 0..6 in the world frame (base · A1 … Ai), without the tool; frames[0] = base.
std::array<Eigen::Isometry3d, 7> linkFrames(const PumaModel& m, const Joints& q);

/// Is every joint within its travel (closed interval, with `tol` radians of slack)?
bool withinLimits(const PumaModel& m, const Joints& q, double tol = 1e-12);
/// The first joint (0-based) outside its travel, or -1.
int firstJointOutsideLimits(const PumaModel& m, const Joints& q, double tol = 1e-12);

/// Roll-pitch-yaw as in the Robotics Toolbox's rpy2r default ('zyx'): R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Matrix3d rpyToRotation(double roll, double pitch, double yaw);

} // namespace lcnp
