#pragma once
// The thesis's first controller of §4.2.2, kept as a baseline: hand-coded behaviours instead of a
// learned table ("we wrote behaviors to translate the object along the path, and others to rotate the
// object clockwise or counter-clockwise"). The set and its arbitration follow §1.2–1.3:
//   FollowPath        (§1.3 "one to follow a nominal path"): toward the current waypoint — a push
//                     through the centre along the wanted translation, or, when the turn wanted moves
//                     the object's farthest point more than the translation does, a rotate push
//                     (clockwise or counter-clockwise) at the edge with the largest moment that way.
//   ReturnToPath      (§1.3 "another to get back on the nominal path, when one strays sufficiently far
//                     away from it"): active when the sensed position is farther than `stray` from
//                     the rest of the nominal path; pushes toward the nearest point of it.
//   SlideAlongContact (Fig. 1-9's MoveUpAndRight, Fig. 1-15's ControlMapB): active when Blocked — the
//                     sensed context has a wall on a side the wanted translation points into; the
//                     components into those walls are dropped and the object is pushed along the rest.
// Inhibition (§1.2.3: "we could have the MoveUpAndRight behavior inhibit the MoveRight behavior"): one
// behaviour drives the pusher; SlideAlongContact inhibits the other two, ReturnToPath inhibits
// FollowPath. The behaviours keep no state (Fig. 1-8's are "localized in time").
#include "core/geom/polygon.h"
#include "core/push/push.h"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace lcnp {

enum class Behaviour { None, SlideAlongContact, ReturnToPath, FollowPath };
const char* behaviourName(Behaviour b);  // "none", "slide_along_contact", "return_to_path", "follow_path"

struct BehaviourInput {
  Pose2 at;                   // the sensed pose
  Pose2 target;               // the current waypoint
  std::vector<Pose2> path;    // the nominal path's waypoints
  int segment = 0;            // the segment being run: path[segment] → path[segment + 1]
  uint8_t context = 0;        // the sensed context (ContextBit: +x, −x, +y, −y, ±θ)
  double stray = 0.01;        // ReturnToPath's threshold, metres (strayThreshold)
};

struct BehaviourParams {
  double d = 0.02;          // push length in contact
  double standoff = 0.012;  // the pusher starts this far before the contact point
};

struct BehaviourChoice {
  Behaviour active = Behaviour::None;  // the behaviour that won the arbitration
  std::optional<PushAction> push;      // table frame; nullopt: the active behaviour outputs nothing
  std::string why;                     // the trigger, in words
};

/// "Sufficiently far away" (§1.3), from the scene and not tuned: the nominal path is a chain of grid
/// cells, so an object farther from it than half a cell diagonal is off the path's cells; the sensing
/// ball's radius is added so that the sensing error alone does not trigger the behaviour.
double strayThreshold(double cell_dx, double cell_dy, double sensing_position);

/// The arbitration of one cycle; `objectLocal` is the outline in the object frame (origin = centroid).
BehaviourChoice chooseBehaviour(const Polygon& objectLocal, const BehaviourInput& in, const BehaviourParams& p);

/// A push along `dir` (table frame, any length) through the object's centre from its far side, the
/// contact moving `len` metres (capped at p.d); nullopt for a zero direction.
std::optional<PushAction> translatePush(const Polygon& objectLocal, const Pose2& at, Vec2 dir, double len,
                                        const BehaviourParams& p);
/// A push along an edge's inward normal, at the point a fifth of an edge in from either end that has
/// the largest moment about the centre in the sense wanted (sign > 0: counter-clockwise), the
/// contact moving `len` (capped at p.d).
std::optional<PushAction> rotatePush(const Polygon& objectLocal, const Pose2& at, int sign, double len,
                                     const BehaviourParams& p);

} // namespace lcnp
