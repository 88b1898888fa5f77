#pragma once
// The action set of a pushed object (§4.2.2): k equally spaced pushing points along each edge of the
// outer loop, l push directions spread over [n̂ − θ_max, n̂ + θ_max] about the inward edge normal n̂,
// push length d (optionally also d/2, d/4 … for fine approach). Actions live in the object frame
// and are mapped to the table frame at the current sensed pose.
#include "core/geom/polygon.h"
#include "core/push/push.h"

#include <vector>

namespace lcnp {

struct ActionSetParams {
  int k = 4;                              // pushing points per edge
  int l = 5;                              // directions per point
  double d = 0.02;                        // push length, metres
  double theta_max = degToRad(60.0);      // half-spread of the directions about the normal
  int length_levels = 3;                  // 1: only d (the thesis); 2: d and d/2; 3: d, d/2, d/4 …
  double standoff = 0.012;                // the pusher starts this far before the contact point (room for sensing error)
};

/// One push in the object frame: contact point on an edge, unit direction (into the object), length.
struct PushPrimitive {
  int id = 0;
  int edge = 0, point = 0, direction = 0, level = 0;
  Vec2 contact;
  Vec2 dir;
  double length = 0;
};

/// Every primitive of the object (edges of the outer loop, which must be CCW as normalized).
/// Size = edges · k · l · length_levels (120 for the 6-edged L-shape with k = 4, l = 5, one length as in the thesis).
std::vector<PushPrimitive> makeActionSet(const Polygon& objectLocal, const ActionSetParams& p);

/// The primitive as a table-frame push [x y dx dy] for the object at `at`: the pusher starts
/// `standoff` before the contact point and travels standoff + length.
PushAction toTableFrame(const PushPrimitive& a, const Pose2& at, double standoff);

} // namespace lcnp
