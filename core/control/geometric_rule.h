#pragma once
// The thesis's second controller (§4.2.2, Fig. 4-11), kept as a baseline: a geometric rule instead of
// a learned table. The line Ol from the centre O opposite to the wanted translation meets the outline;
// the edge holding the farthest crossing is pushed along the translation, at the point of that edge
// whose moment about O turns the object the wanted way (Mason's rule: a push line passing left of the
// centre turns it counter-clockwise); when the edge has no such point the adjacent edges are tried.
#include "core/geom/polygon.h"
#include "core/push/push.h"

#include <optional>

namespace lcnp {

struct GeometricRuleParams {
  double d = 0.02;          // push length in contact
  double standoff = 0.012;  // the pusher starts this far before the contact point
};

/// The edge of the loop (index i: l[i] → l[i+1]) holding the farthest crossing of the ray from the
/// origin along `dir`, and that crossing's distance (`*t`); -1 when the ray meets no edge. For the ray
/// opposite a wanted translation this is the far side of the object, where a push along the
/// translation passes through the centre (Fig. 4-11's R).
int farthestRayCrossing(const Loop& l, Vec2 dir, double* t = nullptr);

/// The push (table frame) the rule picks to move the object from `at` toward `target`; nullopt when
/// the wanted motion is below a millimetre and a degree or no edge offers a point.
std::optional<PushAction> geometricRulePush(const Polygon& objectLocal, const Pose2& at, const Pose2& target,
                                            const GeometricRuleParams& p);

} // namespace lcnp
