#pragma once
// The ICR solver of §4.2.1: support friction (eq. 4.8/4.9), the moment balance solved for the ICR by
// bracketed root finding (Boost.Math TOMS 748), Mason's voting rule, the ICR loci over ψ with γ(ψ)
// (Fig. 4-8), and the sticking/sliding decision at the contact friction cone.
//
// Everything here is in the object frame and per unit pusher speed. A twist is (v_c, ω): the
// velocity of the object's material point at the contact c and the angular velocity.
// Sign conventions: n is the inward normal at the contact, t = −J n (so n = J t, t runs CCW along
// the outline); the contact force F is what the pusher applies to the object.
#include "core/geom/vec2.h"
#include "core/push/support.h"

#include <vector>

namespace lcnp {

/// An external wrench on the object besides the pusher and the support friction (e.g. penalty
/// contact forces, eq. 4.18/4.19): force and moment about the object-frame origin.
struct Wrench {
  Vec2 force;
  double moment = 0;
};
/// The wrench of point forces (object frame) about the origin.
Wrench pointForcesWrench(const std::vector<Vec2>& points, const std::vector<Vec2>& forces);

/// Support friction: a_i = μ·f_i at points p_i. `scale` is the friction of the whole object (μ m g).
struct FrictionModel {
  std::vector<Vec2> points;
  std::vector<double> a;
  double size = 1;  // largest |p_i| (a length scale for the twist parametrisation)
  FrictionModel() = default;
  FrictionModel(const SupportSet& s, double mu_scale);
};

/// The sticking twist for a given motion direction m (unit) of the contact point c: the ω whose
/// friction moment about c balances the external moment (eq. 4.9 in the frame of the ray of motion).
struct MotionSolve {
  double omega = 0;  // per unit |v_c|
  Vec2 force;        // contact force that balances friction and the external wrench
  double beta = 0;   // the root in the compact parametrisation ω = tan β / size
  int iterations = 0;
};
/// `beta_guess` (if finite) warm-starts the root finder; the bracket comes from the sign at
/// translation (which Mason's voting rule predicts).
MotionSolve solveMotion(const FrictionModel& fm, Vec2 c, Vec2 m, const Wrench& ext, double beta_guess = NAN);

/// Mason's voting rule (Fig. 4-3): the sense of rotation (+1 CCW, −1 CW, 0 translation) from the rays
/// R_l, R_r (friction-cone edges) and R_p (pushing direction) at c, relative to the centre of
/// friction `com`. `tol` decides a tie.
int votingRuleSense(Vec2 c, Vec2 n, Vec2 push_dir, double mu_c, Vec2 com, double tol = 1e-12);

enum class ContactKind { None, Stick, Slide };
struct ContactSolution {
  ContactKind kind = ContactKind::None;
  int side = 0;      // slide: +1 when the force lies on the +t cone edge, −1 on the −t edge
  Vec2 vc;           // velocity of the object's point c per unit pusher speed
  double omega = 0;  // angular velocity per unit pusher speed
  Vec2 force;        // contact force (units of Σ a_i)
  double slip = 0;   // (v_c − u)·t: object relative to pusher along t
  double beta = NAN, psi = NAN;  // warm-start values for the next solve
  double slide_s = NAN, slide_w = NAN;
  int pivot = -1;    // slide: the support point the object pivots about (the ICR on it), else −1
};

/// Point contact at c on a face with inward normal n, pusher velocity u (object frame, any length):
/// stick when the sticking force lies in the friction cone (half-angle atan μ_c), else slide with the
/// force on the cone edge. `guess` warm-starts the root finders.
ContactSolution solveFaceContact(const FrictionModel& fm, Vec2 c, Vec2 n, Vec2 u, double mu_c, const Wrench& ext,
                                 const ContactSolution* guess = nullptr);

/// Sticking solve with the contact point moving with u (used at vertices and wedged discs).
ContactSolution solveStick(const FrictionModel& fm, Vec2 c, Vec2 u, const Wrench& ext, const ContactSolution* guess = nullptr);

/// The ICR (object frame) of a twist; nullopt-like: returns false for a translation.
bool icrOf(Vec2 c, Vec2 vc, double omega, Vec2* icr);

/// One sample of the ICR loci of Fig. 4-5/4-8: motion direction ψ (angle of the ray of motion from
/// the inward normal), the ICR x_r and the force angle γ (from the normal).
struct IcrLocusPoint {
  double psi = 0, gamma = 0;
  bool translation = false;
  Vec2 icr;
};
/// The chains of Fig. 4-8: ψ sampled over (−π/2, π/2) about n; a chain keeps the samples whose γ lies in
/// the friction cone, split where ψ + π/2 crosses the direction of the centre (the sense changes).
std::vector<std::vector<IcrLocusPoint>> icrLociChains(const FrictionModel& fm, Vec2 c, Vec2 n, double mu_c,
                                                      int samples = 181);
/// The motion cone: the exact ψ at which γ(ψ) = ∓atan μ_c (bisection on the remaining range, as the
/// thesis suggests). Sticking ⟺ the ray of pushing lies in [psi_lo, psi_hi].
void motionCone(const FrictionModel& fm, Vec2 c, Vec2 n, double mu_c, const Wrench& ext, double* psi_lo, double* psi_hi);

} // namespace lcnp
