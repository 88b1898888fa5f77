#pragma once
// Plain 2-D vector and pose. SI units: metres, radians.
#include <cmath>

namespace lcnp {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;
inline double degToRad(double d) { return d * (kPi / 180.0); }
inline double radToDeg(double r) { return r * (180.0 / kPi); }

struct Vec2 {
  double x = 0, y = 0;
};

inline Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
inline Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
inline Vec2 operator-(Vec2 a) { return {-a.x, -a.y}; }
inline Vec2 operator*(double s, Vec2 a) { return {s * a.x, s * a.y}; }
inline Vec2 operator*(Vec2 a, double s) { return {s * a.x, s * a.y}; }
inline Vec2& operator+=(Vec2& a, Vec2 b) { a.x += b.x; a.y += b.y; return a; }
inline Vec2& operator-=(Vec2& a, Vec2 b) { a.x -= b.x; a.y -= b.y; return a; }
inline bool operator==(Vec2 a, Vec2 b) { return a.x == b.x && a.y == b.y; }
inline double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
/// z of the 3-D cross product: > 0 when b is counter-clockwise of a.
inline double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
inline double norm(Vec2 a) { return std::hypot(a.x, a.y); }
inline double norm2(Vec2 a) { return a.x * a.x + a.y * a.y; }
inline Vec2 perpLeft(Vec2 a) { return {-a.y, a.x}; }
inline Vec2 rotate(Vec2 a, double c, double s) { return {c * a.x - s * a.y, s * a.x + c * a.y}; }
inline Vec2 rotate(Vec2 a, double theta) { return rotate(a, std::cos(theta), std::sin(theta)); }
inline Vec2 normalized(Vec2 a) { double n = norm(a); return n > 0 ? Vec2{a.x / n, a.y / n} : Vec2{}; }

/// Wraps an angle to [0, 2π).
inline double wrapTwoPi(double a) {
  if (a >= 0 && a < kTwoPi) return a;  // the common case, without fmod (the same result)
  a = std::fmod(a, kTwoPi);
  if (a < 0) a += kTwoPi;
  if (a >= kTwoPi) a -= kTwoPi;
  return a;
}
/// Wraps an angle to (-π, π].
inline double wrapPi(double a) {
  a += kPi;
  if (a > 0 && a < kTwoPi) return a - kPi;  // the common case, without fmod (the same result)
  a = std::fmod(a, kTwoPi);
  if (a <= 0) a += kTwoPi;
  return a - kPi;
}

/// Configuration of a planar body: the reference point at (x, y), turned by theta (radians, CCW).
struct Pose2 {
  double x = 0, y = 0, theta = 0;
};

/// Object frame → table frame.
inline Vec2 transformPoint(const Pose2& p, Vec2 local) {
  return Vec2{p.x, p.y} + rotate(local, p.theta);
}
/// Table frame → object frame.
inline Vec2 inverseTransformPoint(const Pose2& p, Vec2 world) {
  return rotate(world - Vec2{p.x, p.y}, -p.theta);
}
/// a ∘ b: first b in a's frame, then a.
inline Pose2 compose(const Pose2& a, const Pose2& b) {
  Vec2 t = transformPoint(a, {b.x, b.y});
  return {t.x, t.y, a.theta + b.theta};
}
inline Pose2 inverse(const Pose2& p) {
  Vec2 t = rotate(Vec2{-p.x, -p.y}, -p.theta);
  return {t.x, t.y, -p.theta};
}
/// The motion b relative to a, in a's frame (a⁻¹ ∘ b), angle wrapped to (-π, π].
inline Pose2 relative(const Pose2& a, const Pose2& b) {
  Pose2 r = compose(inverse(a), b);
  r.theta = wrapPi(r.theta);
  return r;
}

} // namespace lcnp
