#pragma once
// A pushed object prepared once for many pushes (§4.2.1): its outline's edges, the support friction
// and, for a round pusher, the offset features of the disc. `pushFree` integrates one finite push in
// free space; simulatePush (push.h) adds obstacles on top of it.
#include "core/push/icr.h"
#include "core/push/push.h"
#include "core/push/support.h"

#include <functional>
#include <string>
#include <vector>

namespace lcnp {

/// Where the pusher touches the object. Point pusher: Edge (param = fraction along the edge) or
/// Vertex. Round pusher: Edge (the disc on the edge's offset; param = fraction of the contact point),
/// Arc (rolling round convex vertex `index`; param = angle of the disc centre about it) or Apex
/// (wedged at reflex vertex `index`, touching both edges).
enum class FeatureKind { Free, Edge, Vertex, Arc, Apex };
struct ContactFeature {
  FeatureKind kind = FeatureKind::Free;
  int index = -1;
  double param = 0;
};

struct PushModel {
  struct Edge {
    Vec2 a, b, t, n;  // t along a→b, n = J t inward
    double len = 0;
  };
  Loop outline;              // outer loop, CCW, object frame
  std::vector<Edge> edges;   // edge i runs from vertex i to i+1
  std::vector<double> turn;  // turning angle at each vertex (> 0 convex)
  SupportSet support;
  FrictionModel friction;
  double mu_contact = 0.3, mu_support = 0.5, radius = 0;
  double size = 0, tol_on = 0;
  // Round pusher: the range of each offset edge (fractions) and arc (angles), apex centres.
  std::vector<std::pair<double, double>> lam_range, arc_range;
  std::vector<Vec2> apex;  // disc centre wedged at reflex vertex j (only for reflex j)
  Vec2 centre_of_friction;
};

/// Prepares an object: `outline` is the object-frame outer loop (either orientation), `support` its
/// support set. Throws InputError when the outline is degenerate or the disc is too large for a
/// reflex corner.
PushModel makePushModel(const Loop& outline, const SupportSet& support, double mu_contact, double pusher_radius,
                        double mu_support = 0.5);
/// Replaces the support set (e.g. a fresh Random3 draw) without rebuilding the outline data.
void setSupport(PushModel& m, const SupportSet& support);
/// The model a PushParams describes (Random3 draws from rng).
PushModel makePushModel(const Polygon& object, const PushParams& params, std::mt19937_64& rng);

/// Per-step hook of the integrator (obstacles): given the pose before and the proposed pose after a
/// step it may change `to` (a contact response) and returns true when it did. The integrator then
/// finds the pusher again; a pusher left inside the object means the push is jammed and stops.
struct PusherMotion {
  Vec2 from, to;  // the pusher tip (disc centre) over the step, table frame
  Vec2 normal;    // unit inward normal of the touched face at the start of the step, table frame
};
using StepHook = std::function<bool(const Pose2& from, Pose2& to, const PusherMotion& pusher)>;
/// The external wrench (object frame) acting at a pose, re-evaluated at the start of every step.
using WrenchAt = std::function<Wrench(const Pose2& pose)>;

struct FreePushOptions {
  double step = 0.0005;          // pusher travel per integration step, metres (RK4)
  bool record_steps = false;
  Wrench external;               // constant extra wrench on the object (object frame)
  WrenchAt external_at;          // optional: a pose-dependent one (penalty forces); replaces `external`
  StepHook hook;                 // optional: contact response after each step
  double jam_tolerance = 1e-6;   // metres the pusher may end inside the object after a hooked step
};

struct FreePushResult {
  PushResult result;
  ContactFeature end_feature;    // contact at the end (Free when none)
  int corner_turns = 0;
  bool separated = false;        // the pusher left a face by moving away from it
  bool start_inside = false;     // the pusher started inside the object: nothing was done
  bool jammed = false;           // a contact response left the pusher inside the object: stopped
  bool stalled = false;          // the push made no progress (or hit the step bound): stopped at the last valid pose
  int hooked_steps = 0;          // steps the hook changed
  std::vector<Pose2> path_poses; // pushPath: the pose at every path point
};

/// One straight push in free space (no obstacles). The pose is the object's (table frame).
FreePushResult pushFree(const PushModel& m, const Pose2& pose, const PushAction& action, const FreePushOptions& opt = {});
/// The pusher along a polyline (table frame); the contact carries over from segment to segment.
FreePushResult pushPath(const PushModel& m, const Pose2& pose, const std::vector<Vec2>& path,
                        const FreePushOptions& opt = {});

/// The instantaneous answer at a contact on the boundary: the object's twist (table frame: vx, vy, ω
/// of the reference point) per unit pusher speed along `dir`, the contact mode and force.
struct InstantPush {
  ContactKind kind = ContactKind::None;
  ContactFeature feature;
  Vec2 velocity;        // of the object's reference point, table frame
  double omega = 0;
  Vec2 contact_point;   // table frame
  Vec2 contact_force;   // table frame, units of μ_s·(weights summing to 1)
  bool has_icr = false;
  Vec2 icr;             // table frame
};
InstantPush instantPush(const PushModel& m, const Pose2& pose, Vec2 pusher, Vec2 dir, const Wrench& ext = {});

} // namespace lcnp
