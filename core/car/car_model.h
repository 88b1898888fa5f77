#pragma once
// The car of §4.3 (Barraquand and Latombe's model): ẋ = v cos θ, ẏ = v sin θ, θ̇ = (v / L) tan φ,
// configuration (x, y, θ) of the rear-axle midpoint. Motions are integrated exactly along arcs, and a
// collision with an obstacle stops the car: no further motion is permitted (§4.3.1).
#include "core/geom/polygon.h"

#include <array>
#include <vector>

namespace lcnp {

struct CarParams {
  double length = 4.0;         // body length, metres
  double width = 1.8;          // body width, metres
  double wheelbase = 2.5;      // L of the equations (rear axle to front axle)
  double rear_overhang = 0.75; // body behind the rear axle (the reference point)
  double v_max = 1.0;          // m/s
  double phi_max = degToRad(35.0);  // steering limit, radians
  /// Smallest turning radius of the reference point, L / tan φ_max.
  double minTurnRadius() const;
};

/// One control (v, φ), held constant for a time step.
struct CarAction {
  double v = 0;    // m/s, signed (backwards < 0)
  double phi = 0;  // steering angle, radians (> 0 turns left when driving forwards)
};

/// The thesis's partition of the control space, r = 6: v ∈ {+v_max, −v_max} × φ ∈ {+φ_max, 0, −φ_max},
/// in that order (index 0..2 forwards, 3..5 backwards).
std::vector<CarAction> carActions(const CarParams& car);

/// Exact solution of the car's equations from q under a constant action for time t (a straight line
/// when φ = 0, else a circular arc of radius L / tan φ).
Pose2 integrateArc(const Pose2& q, const CarAction& a, double wheelbase, double t);

/// Poses along one action at equal time steps from q, with each pose's cos θ and sin θ, stepped by a
/// rotation recurrence: one step turns the heading by the same angle and moves the reference point by
/// the same chord in the car's frame, so no pose needs trigonometry (collision checks sample motions
/// densely). Equal to integrateArc up to rounding.
struct ArcStepper {
  ArcStepper(const Pose2& q, const CarAction& a, double wheelbase, double dt);
  void step();
  Pose2 pose;
  double c = 1, s = 0;  // cos and sin of pose.theta

 private:
  double dth_ = 0, cd_ = 1, sd_ = 0, fx_ = 0, fy_ = 0;
};

/// The same car with its body grown by `margin` on every side (for clearance checks).
CarParams grownCar(const CarParams& car, double margin);

/// The body rectangle in the car frame (x forwards, reference point at the rear axle), CCW.
Polygon carPolygon(const CarParams& car);

/// What a motion did: where it ended, whether a collision stopped it, the time actually driven.
struct CarMotion {
  Pose2 end;
  bool collided = false;
  double time = 0;
};

/// The collision test shared by our planner, the controllers and the OMPL peer: the car polygon at a
/// pose against every obstacle polygon (core/geom polygonsOverlap, touching counts) and the workspace
/// rectangle.
class CarCollider {
 public:
  CarCollider(const CarParams& car, std::vector<Polygon> obstacles, const Box2& workspace, double check_step = 0.1);

  /// Does the car at q overlap an obstacle or leave the workspace?
  bool collides(const Pose2& q) const;
  /// The same with cos θ and sin θ of q already known.
  bool collides(const Pose2& q, double cos_theta, double sin_theta) const;
  /// Drives action a for time t from q, checking the swept motion every check_step metres of the
  /// fastest-moving body corner; on a collision it stops at the last free pose (refined by
  /// bisection) and reports collided = true. A start pose in collision does not move at all.
  CarMotion move(const Pose2& q, const CarAction& a, double t) const;
  /// True when the whole motion is free (the same samples as move(), without the refinement).
  bool motionFree(const Pose2& q, const CarAction& a, double t) const;

  const CarParams& car() const { return car_; }
  const Polygon& body() const { return body_; }
  const std::vector<Polygon>& obstacles() const { return obstacles_; }
  const Box2& workspace() const { return ws_; }
  double checkStep() const { return step_; }
  /// Number of collides() calls so far (for benchmarks: both planners pay for the same test).
  size_t checks() const { return checks_; }

 private:
  int samplesFor(const CarAction& a, double t) const;
  CarParams car_;
  Polygon body_;
  std::vector<Polygon> obstacles_;
  std::vector<Box2> boxes_;
  Box2 ws_;
  double step_;
  double reach_;  // largest distance of a body corner from the reference point
  mutable size_t checks_ = 0;
};

} // namespace lcnp
