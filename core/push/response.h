#pragma once
// Contact response (§4.2.3) for a pushed object among static obstacles.
//
// How simulatePush uses it, per integration step (pusher advanced by one step, the pushing mechanics
// give the object's desired incremental motion `target`):
//   Sequential: outcome = constrainedStep(obj, pose, target, field, graph, PusherStep{...}, opts);
//               pose = outcome.pose;                  // (the pusher overload keeps the tip out)
//   Penalty:    forces  = penaltyForces(graph);       // fold into the ICR moment balance with the
//                                                     // support forces, then compute `target`
//               updatePenaltyForces(graph, screwBetween(pose, target), params.penalty);
//               outcome = constrainedStep(...);       // same geometric guard: never inside an obstacle
// constrainedStep is the sequential method (Fig. 4-16): the motion is clipped at the first contact,
// the remaining motion is projected so no contact point moves into its obstacle (it slides along the
// edge, frictionless) and the pusher's tip stays out of the object, and this is repeated until every
// constraint holds or the motion is used up (at most max_iterations rounds).
#include "core/push/contact_graph.h"
#include "core/push/push.h"

#include <vector>

namespace lcnp {

/// An external point force on the pushed object (table frame), to join the support forces.
struct PointForce {
  Vec2 point;
  Vec2 force;
};

struct ResponseOptions {
  int max_iterations = 8;       // clip–project rounds per step
  double contact_tol = 1e-6;    // metres: features closer than this are in contact
  double backoff = 1e-8;        // metres: stop this far short of a contact (keeps a positive gap)
};

struct StepOutcome {
  Pose2 pose;                   // where the object ends (never penetrating by more than 1e-9 m)
  double fraction = 1.0;        // share of the desired motion's sweep achieved (1 = moved freely)
  bool blocked = false;         // the motion was stopped or changed by a contact
  int iterations = 0;
  std::vector<ContactConstraint> contacts;  // contacts at `pose` (within contact_tol)
};

/// The pusher driving the object during the step: its tip moves from `from` to `to` (table frame) and
/// touches the object at `from` on a face with unit inward normal `normal` (table frame, at the start
/// of the step). When given, the constrained motion also keeps the tip out of the object: the object
/// gives way to the pusher while it slides along an obstacle (a wall slide), instead of stopping
/// behind it; if both cannot hold (pushing straight into a wall) the obstacles win.
struct PusherStep {
  Vec2 from, to;
  Vec2 normal;
};

/// The desired finite motion (pose → target) constrained by the obstacles (sequential method).
/// Updates `graph` (if given) with the contacts at the final pose.
StepOutcome constrainedStep(const PreparedObject& object, const Pose2& pose, const Pose2& target,
                            const ObstacleField& field, ContactGraph* graph,
                            const ResponseOptions& opts = {});
/// The same with the pusher as a constraint (recommended inside the push integrator).
StepOutcome constrainedStep(const PreparedObject& object, const Pose2& pose, const Pose2& target,
                            const ObstacleField& field, ContactGraph* graph, const PusherStep& pusher,
                            const ResponseOptions& opts = {});

/// Finite motion of the body, about its pose's reference point: d = displacement of (x, y), dθ.
struct BodyDelta {
  Vec2 d;
  double dtheta = 0;
};
/// Projects a desired motion so that no contact point moves against its normal, neither at the start
/// (velocity) nor over the whole step (chord): the closest motion in the metric |d|² + (ρ dθ)².
/// `drivers` (optional) are points that must move at least `push` along their normal over the step
/// (n·Δp ≥ push): the pusher. A contact with gap > keep may close it down to `keep`: n·Δp ≥ −(gap − keep).
/// (Start velocity and chord both bounded this way keep the whole arc out: the arc lies above the
/// chord when it curves away from the obstacle and above its start tangent otherwise.)
struct DriverConstraint {
  Vec2 point, normal;
  double push = 0;
};
BodyDelta projectMotion(const BodyDelta& desired, const Pose2& pose,
                        const std::vector<ContactConstraint>& contacts, double rho,
                        const std::vector<DriverConstraint>& drivers = {}, double keep = 0.0);

/// Penalty method, eq. 4.18 and 4.19: for each contact in the graph, Δx_n and Δx_t are the normal and
/// tangential displacement of the object's contact point under the incipient motion m;
/// f_n ← f_n − K_n Δx_n l_c, f_t ← f_t − K_t Δx_t l_c, |f_t| ≤ l_c C + μ f_n; f_n below a threshold
/// sets both to zero. The forces live on the graph's records.
void updatePenaltyForces(ContactGraph& graph, const ScrewMotion& incipient, const PenaltyParams& p,
                         double threshold = 1e-9);
/// The graph's penalty forces as point forces on the object (table frame).
std::vector<PointForce> penaltyForces(const ContactGraph& graph);

} // namespace lcnp
