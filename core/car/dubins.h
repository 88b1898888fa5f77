#pragma once
// Dubins paths (Dubins 1957; Shkel and Lumelsky 2001): the shortest ways between two poses for a car
// that drives one way only and turns at its smallest radius, as three pieces (turn / straight /
// turn). The backchaining planner tries them as analytic shots from the start to the states it
// expands (Dolgov et al.'s "analytic expansion" of Hybrid A*): in open space the search can stop
// as soon as a free one-way path to the start exists, instead of filling the space with states.
#include "core/car/car_model.h"

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace lcnp {

/// One constant action held for a time.
struct CarPiece {
  CarAction action;
  double time = 0;
};

struct DubinsPath {
  std::string word;               // "LSL", "RSR", "LSR", "RSL", "RLR", "LRL"
  std::array<CarPiece, 3> pieces; // in driving order
  double length = 0;              // metres driven by the reference point
};

/// Every Dubins word that joins a to b, shortest first, driving forwards (v = +v_max) or, with
/// `backwards`, backwards all the way (v = −v_max). Turns use ±φ_max (radius L / tan φ_max). Each
/// path returned ends on b (checked by integrating its pieces with integrateArc).
std::vector<DubinsPath> dubinsPaths(const CarParams& car, const Pose2& a, const Pose2& b, bool backwards = false);
/// The first of them (the shortest), checking only as many words as it takes.
std::optional<DubinsPath> dubinsShortest(const CarParams& car, const Pose2& a, const Pose2& b, bool backwards = false);

/// The pose after driving the pieces from q.
Pose2 drivePieces(const CarParams& car, const Pose2& q, const std::vector<CarPiece>& pieces);

} // namespace lcnp
