#pragma once
// Incremental planar motion as a screw (§4.2.3, Chasles): a rotation dθ about a fixed centre (the ICR)
// or a pure translation. Under a screw every point moves on a circular arc or a segment, which is what
// makes continuous collision detection an arc–segment intersection (eq. 4.17).
#include "core/geom/vec2.h"

namespace lcnp {

struct ScrewMotion {
  bool translation = true;  // true: pure translation by `shift`; false: rotation dtheta about `centre`
  Vec2 centre;              // table frame (the ICR), used when !translation
  double dtheta = 0;        // radians, CCW > 0, used when !translation (not wrapped: |dθ| may exceed π)
  Vec2 shift;               // table frame, used when translation
};

/// Below this |dθ| a motion is treated as a translation (its ICR would be farther than ~1e9 × the step).
constexpr double kScrewMinAngle = 1e-12;

/// The screw that takes pose `from` to pose `to` (eq. 4.16); dθ = to.theta − from.theta, not wrapped.
ScrewMotion screwBetween(const Pose2& from, const Pose2& to);
/// Rotation by dtheta about a table-frame centre (e.g. an ICR from the pushing mechanics).
ScrewMotion screwAbout(Vec2 centre, double dtheta);
ScrewMotion screwTranslation(Vec2 shift);
/// The fraction t of the motion (t in [0, 1], 1 = the whole motion; other t extrapolate).
ScrewMotion scaledScrew(const ScrewMotion& m, double t);
/// A table-frame point carried by the moving body after the fraction t of the motion.
Vec2 applyScrew(Vec2 p, const ScrewMotion& m, double t = 1.0);
/// The body's pose after the fraction t of the motion.
Pose2 applyScrew(const Pose2& from, const ScrewMotion& m, double t = 1.0);
/// d/dt at parameter t of the point that is at p when t = 0 (table frame; the motion spans t ∈ [0, 1]).
/// For a rotation the velocity of a point currently at q is dθ·perp(q − centre): use t = 0.
Vec2 screwVelocity(Vec2 p, const ScrewMotion& m, double t = 0.0);
/// Upper bound of how far any point within `radius` of `ref` moves along the motion (arc length).
double screwSweep(const ScrewMotion& m, Vec2 ref, double radius);

} // namespace lcnp
