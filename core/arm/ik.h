#pragma once
// Closed-form inverse kinematics of the Puma 560 family: up to 8 solutions, one per branch
// (shoulder right/left × elbow up/down × wrist flip/no flip), and the one nearest the current joints.
#include "core/arm/puma.h"

#include <optional>
#include <string>
#include <vector>

namespace lcnp {

/// The three binary choices of a Puma solution, defined geometrically (see branchOf).
struct IkBranch {
  bool right_arm = true;    // the wrist centre lies ahead of the shoulder along frame 1's x axis (qz is right)
  bool elbow_up = false;    // the elbow lies above the shoulder–wrist line, seen along the reach (qn is up, qz is down)
  bool wrist_flip = false;  // sin(q5) < 0
  /// "right/up/noflip" style name.
  std::string name() const;
  /// 0..7: bit 0 = left, bit 1 = elbow down, bit 2 = flip (so 0 = right/up/noflip).
  int index() const { return (right_arm ? 0 : 1) | (elbow_up ? 0 : 2) | (wrist_flip ? 4 : 0); }
  bool operator==(const IkBranch& o) const = default;
};

struct IkSolution {
  Joints q;                    // each joint mapped into its travel when a 2π shift allows it
  IkBranch branch;
  bool within_limits = false;  // every joint within its travel
  bool wrist_singular = false; // q5 ≈ 0 (q4 and q6 not separable: q4 kept at the reference)
};

/// Why the model cannot use the closed form (a1 ≠ 0, twists other than the Puma's, ...), or nullopt.
std::optional<std::string> pumaGeometryProblem(const PumaModel& m);

/// All 8 solutions for the tool pose T (world frame), or none when the wrist centre is out of reach.
/// Where a joint's travel spans more than 2π−, the copy of the angle nearest `reference` (default
/// zeros) is chosen among those within its travel. Throws std::invalid_argument for a non-Puma model.
std::vector<IkSolution> inverseKinematics(const PumaModel& m, const Eigen::Isometry3d& T,
                                          const Joints& reference = Joints::Zero());

/// The solution within limits nearest `current` (Euclidean joint distance, each joint weighted by
/// `weights`, default all 1), or nullopt when there is none.
std::optional<IkSolution> nearestInverseKinematics(const PumaModel& m, const Eigen::Isometry3d& T,
                                                   const Joints& current,
                                                   const Joints& weights = Joints::Ones());

/// The branch a joint vector is on, computed from the link frames (not from the IK's formulas).
IkBranch branchOf(const PumaModel& m, const Joints& q);

/// Position error (metres) and rotation error (radians, angle of R_a^T R_b) between two poses.
double positionError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b);
double rotationError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b);

} // namespace lcnp
