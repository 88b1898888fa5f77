#pragma once
// Quasi-static pushing simulator (§4.2.1, §4.2.3): the public contract the rest of the engine uses.
// An action [x y dx dy] moves the pusher tip in the table frame from (x, y) by (dx, dy).
#include "core/geom/polygon.h"
#include "core/scene/scene.h"

#include <random>
#include <string>
#include <vector>

namespace lcnp {

struct PushAction {
  Vec2 start;  // table frame, metres
  Vec2 delta;  // table frame, metres
};

enum class ContactResponse { Sequential, Penalty };
enum class ContactMode { None, Stick, Slide, Mixed };
const char* contactModeName(ContactMode m);  // "none", "stick", "slide", "mixed"

struct PenaltyParams {
  double k_n = 2000.0;        // normal stiffness K_n, N/m per metre of contact length
  double k_t = 500.0;         // tangential stiffness K_t
  double contact_length = 0.005;  // l_c, metres
  double cohesion = 0.0;      // C, N/m
  double mu = 0.3;            // Coulomb coefficient at obstacle contacts
};

struct PushParams {
  double mu_contact = 0.3;     // pusher–object friction μ_c (friction cone half-angle atan μ_c)
  double mu_support = 0.5;     // object–table friction μ (scales support friction; matters with penalty contacts)
  double pusher_radius = 0.0;  // 0 = point pusher
  double step = 0.0005;        // pusher advance per integration step, metres (RK4)
  SupportModel support;        // Hull, Random3 (redrawn per push from the rng) or explicit Points
  ContactResponse response = ContactResponse::Sequential;
  PenaltyParams penalty;
  double weight = 1.0;         // m·g of the object, N: scales the support friction against penalty forces
};

/// What the pushed object lives among: static obstacles (table frame) and its own shape (object frame,
/// area centroid at the origin). Non-selected objects are passed as obstacles.
struct PushEnvironment {
  Polygon object;
  std::vector<Obstacle> obstacles;
  Box2 workspace{0, 0, 0.4572, 0.4572};
};

/// One contact between the pushed object and an obstacle (§4.2.3): type A = obstacle vertex on an
/// object edge, type B = object vertex on an obstacle edge.
struct CollisionContact {
  std::string obstacle_id;
  Vec2 point;        // table frame
  char type = 'A';   // 'A' or 'B'
  int vertex = -1;   // index of the vertex involved (on the obstacle for A, on the object for B)
  int edge = -1;     // index of the edge involved (on the object for A, on the obstacle for B)
};

struct PushStep {
  Pose2 pose;          // object pose after this step
  Vec2 pusher;         // pusher tip after this step
  ContactMode mode = ContactMode::None;
};

struct PushResult {
  Pose2 before, after;
  bool contact = false;      // the pusher touched the object at all
  bool slipped_off = false;  // the pusher left the pushed edge before the end of the action
  ContactMode mode = ContactMode::None;
  double pusher_travel = 0;  // distance the pusher moved while in contact, metres
  std::vector<CollisionContact> collisions;  // obstacle contacts at the end of the push
  std::vector<PushStep> steps;               // filled only when asked (record_steps)
  bool jammed = false;        // an obstacle stopped the object and the pusher stalled against it
  bool start_inside = false;  // the pusher started inside the object: nothing was done
  bool stalled = false;       // the integration stopped making progress (step bound): ended at the last valid pose
  int corner_turns = 0;       // the pusher went round a vertex onto the next edge
};

/// Simulates one finite push of the object at `pose`. `rng` is used only by the Random3 support.
PushResult simulatePush(const PushEnvironment& env, const Pose2& pose, const PushAction& action,
                        const PushParams& params, std::mt19937_64& rng, bool record_steps = false);

} // namespace lcnp
