#pragma once
// Random pushing cases for the property and oracle tests: star-shaped polygons (convex and not),
// hull or explicit supports, point or round pushers, pushes aimed at a random boundary point.
#include "core/push/push_model.h"
#include "core/push/support.h"

#include <algorithm>
#include <random>
#include <vector>

namespace lcnp::test {

struct RandomCase {
  Loop outline;  // object frame, centroid at the origin, CCW
  SupportSet support;
  bool hull = true;
  double mu_c = 0.3, radius = 0;
  Pose2 pose;
  PushAction action;
};

inline Loop randomStarPolygon(std::mt19937_64& rng, bool convexish) {
  std::uniform_int_distribution<int> nv(3, 9);
  std::uniform_real_distribution<double> u01(0, 1);
  const int n = nv(rng);
  std::vector<double> ang(n);
  for (int i = 0; i < n; ++i) ang[i] = kTwoPi * (i + 0.15 + 0.7 * u01(rng)) / n;
  Loop l;
  for (int i = 0; i < n; ++i) {
    const double r = convexish ? 0.05 * (0.9 + 0.2 * u01(rng)) : 0.02 + 0.05 * u01(rng);
    l.push_back({r * std::cos(ang[i]), r * std::sin(ang[i])});
  }
  Polygon p;
  p.outer = l;
  const Vec2 c = areaCentroid(p);
  for (Vec2& v : l) v = v - c;
  return l;
}

/// A push aimed at a random point of the boundary from outside, within ±max_dev of the inward normal.
inline PushAction aimedPush(std::mt19937_64& rng, const Loop& l, const Pose2& pose, double radius, double max_dev,
                            double length) {
  std::uniform_real_distribution<double> u01(0, 1);
  const int n = static_cast<int>(l.size());
  const int e = std::uniform_int_distribution<int>(0, n - 1)(rng);
  const Vec2 a = l[e], b = l[(e + 1) % n];
  const Vec2 nin = perpLeft(normalized(b - a));
  const double kind = u01(rng);
  double lam = 0.05 + 0.9 * u01(rng);
  double dev = (2 * u01(rng) - 1) * max_dev;
  if (kind < 0.4) {
    // Near an end of the edge, leaning towards it: slip-offs and corner turns.
    const bool to_b = u01(rng) < 0.5;
    lam = to_b ? 0.8 + 0.18 * u01(rng) : 0.02 + 0.18 * u01(rng);
    dev = (to_b ? -1 : 1) * (0.45 + 0.5 * u01(rng)) * max_dev;
  } else if (kind < 0.5) {
    lam = 0.0;  // at a vertex
    dev = (2 * u01(rng) - 1) * 0.5 * max_dev;
  }
  const Vec2 q = a + lam * (b - a);
  const Vec2 dir = rotate(nin, dev);
  const Vec2 start = q - (radius + 0.002 + 0.005 * u01(rng)) / std::max(0.2, dot(dir, nin)) * dir;
  PushAction act;
  act.start = transformPoint(pose, start);
  act.delta = length * rotate(dir, pose.theta);
  return act;
}

inline bool nonNegative(const std::vector<double>& w) {
  for (double x : w)
    if (x < 0) return false;
  return true;
}

/// A random case; `kind` cycles the mix (0..3: point/hull, point/explicit, disc/hull, disc/explicit).
inline RandomCase randomCase(std::mt19937_64& rng, int kind) {
  std::uniform_real_distribution<double> u01(0, 1);
  for (;;) {
    RandomCase c;
    c.outline = randomStarPolygon(rng, u01(rng) < 0.5);
    c.hull = kind % 2 == 0;
    c.radius = kind >= 2 ? 0.002 + 0.006 * u01(rng) : 0.0;
    c.mu_c = u01(rng) < 0.1 ? 0.0 : 1.2 * u01(rng) * u01(rng);
    if (c.hull) {
      std::vector<Vec2> h = convexHull(c.outline);
      std::vector<double> w = supportForces(h, {0, 0});
      if (!nonNegative(w)) continue;
      c.support = {h, w};
    } else {
      const int k = std::uniform_int_distribution<int>(3, 5)(rng);
      for (int i = 0; i < k; ++i) {
        const double a = u01(rng) * kTwoPi, r = 0.035 * std::sqrt(u01(rng));
        c.support.points.push_back({r * std::cos(a), r * std::sin(a)});
        c.support.weights.push_back(0.2 + u01(rng));
      }
      c.support = explicitSupport(c.support.points, c.support.weights);
    }
    try {
      (void)makePushModel(c.outline, c.support, c.mu_c, c.radius);
    } catch (...) {
      continue;  // disc too large for a reflex corner
    }
    c.pose = {0.2 * u01(rng), 0.2 * u01(rng), kTwoPi * u01(rng) - kPi};
    c.action = aimedPush(rng, c.outline, c.pose, c.radius, degToRad(85), 0.012 + 0.02 * u01(rng));
    return c;
  }
}

} // namespace lcnp::test
