#pragma once
// Reeds–Shepp paths (Reeds and Shepp 1990): the shortest way between two poses for a car that may
// reverse, as up to five pieces at the smallest turning radius. The words are OMPL 1.5's
// (ompl::base::ReedsSheppStateSpace, a well-kept implementation); when lcnp is built without OMPL
// there are none and the planner's analytic shots use the Dubins words only.
#include "core/car/dubins.h"

#include <optional>
#include <vector>

namespace lcnp {

/// True when the build has OMPL's Reeds–Shepp words.
bool reedsSheppAvailable();

struct ReedsSheppPath {
  std::vector<CarPiece> pieces;  // in driving order, zero-length pieces dropped
  double length = 0;             // metres driven by the reference point
  double backward_length = 0;    // of which driven backwards
  int cusps = 0;                 // changes of driving direction inside the path
};

/// The shortest Reeds–Shepp path from a to b (checked to land on b by integrating its pieces), or
/// nothing without OMPL.
std::optional<ReedsSheppPath> reedsSheppPath(const CarParams& car, const Pose2& a, const Pose2& b);

} // namespace lcnp
