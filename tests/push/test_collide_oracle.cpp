// firstContact against a brute-force oracle: dense sampling of the motion with polygonsOverlap, then
// bisection, for random (often non-convex) polygons and random screw motions.
#include "core/push/collide.h"
#include "test_collide_util.h"

#include <gtest/gtest.h>

#include <cstdio>

using namespace lcnp;
using namespace lcnp::testing_collide;

namespace {

bool overlapsAt(const Polygon& local, const Pose2& from, const ScrewMotion& m, double t,
                const std::vector<Obstacle>& obs) {
  Polygon placed = transformed(local, applyScrew(from, m, t));
  for (const Obstacle& o : obs)
    if (polygonsOverlap(placed, o.polygon)) return true;
  return false;
}

// First t in [0, 1] where the moving polygon overlaps an obstacle: `n` samples, then bisection.
std::optional<double> oracleFirstOverlap(const Polygon& local, const Pose2& from, const ScrewMotion& m,
                                         const std::vector<Obstacle>& obs, int n, double t0 = 0, double t1 = 1) {
  double prev = t0;
  for (int j = 1; j <= n; ++j) {
    double t = t0 + (t1 - t0) * j / n;
    if (overlapsAt(local, from, m, t, obs)) {
      double lo = prev, hi = t;
      for (int k = 0; k < 60; ++k) {
        double mid = 0.5 * (lo + hi);
        (overlapsAt(local, from, m, mid, obs) ? hi : lo) = mid;
      }
      return hi;
    }
    prev = t;
  }
  return std::nullopt;
}

std::vector<Obstacle> randomObstacles(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-0.12, 0.12);
  std::vector<Obstacle> obs;
  int n = std::uniform_int_distribution<int>(2, 6)(rng);
  for (int i = 0; i < n; ++i) {
    Obstacle o;
    o.id = "o" + std::to_string(i);
    int nv = std::uniform_int_distribution<int>(3, 9)(rng);
    o.polygon.outer = randomStar(rng, nv, 0.01, 0.06, Vec2{u(rng), u(rng)});
    obs.push_back(o);
  }
  // Sometimes an enclosure with a hole around everything.
  if (std::uniform_int_distribution<int>(0, 3)(rng) == 0) {
    Obstacle pen;
    pen.id = "pen";
    pen.polygon.outer = boxLoop(-0.4, -0.4, 0.4, 0.4);
    pen.polygon.holes = {boxLoop(-0.22, -0.22, 0.22, 0.22)};
    obs.push_back(pen);
  }
  return obs;
}

} // namespace

TEST(CollideOracle, FirstContactMatchesDenseSamplingWithin1e6) {
  std::mt19937_64 rng(20261213);
  std::uniform_real_distribution<double> u(-1, 1);
  int hits = 0, misses = 0, cases = 0;
  for (int attempt = 0; cases < 120 && attempt < 5000; ++attempt) {
    Polygon obj = randomObject(rng);
    std::vector<Obstacle> obs = randomObstacles(rng);
    Pose2 from{0.15 * u(rng), 0.15 * u(rng), kPi * u(rng)};
    if (overlapsAt(obj, from, screwTranslation({}), 0.0, obs)) continue;
    ScrewMotion m = randomScrew(rng, Vec2{from.x, from.y});
    if (cases % 3 == 0) {
      // Aim at an obstacle vertex, overshooting, so that many motions hit.
      const Loop& target = obs[rng() % obs.size()].polygon.outer;
      Vec2 aim = target[rng() % target.size()] - Vec2{from.x, from.y};
      m = screwTranslation(1.3 * aim);
    } else if (cases % 3 == 1 && !m.translation) {
      m.dtheta *= 3;  // longer arcs
    }
    ++cases;
    auto ours = firstContact(obj, from, m, obs);
    auto oracle = oracleFirstOverlap(obj, from, m, obs, 20000);
    if (oracle) {
      ASSERT_TRUE(ours) << "case " << cases << ": oracle t = " << *oracle;
      EXPECT_NEAR(ours->t, *oracle, 1e-6) << "case " << cases;
      // The reported point is where the bodies touch: on the moved object's boundary.
      ++hits;
    } else if (ours) {
      // Only acceptable if the overlap is too brief for 20,000 samples: look just after t.
      auto fine = oracleFirstOverlap(obj, from, m, obs, 2000, ours->t, std::min(1.0, ours->t + 1e-4));
      ASSERT_TRUE(fine) << "case " << cases << ": we report t = " << ours->t << ", no overlap follows";
      EXPECT_NEAR(ours->t, *fine, 1e-6);
      ++hits;
    } else {
      ++misses;
    }
  }
  EXPECT_EQ(cases, 120);
  // The generator must exercise both outcomes.
  EXPECT_GT(hits, 40);
  std::printf("oracle: %d hits, %d misses\n", hits, misses);
  EXPECT_GT(misses, 20);
}

TEST(CollideOracle, ReportedPointAndNormalDescribeTheTouch) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(-1, 1);
  int checked = 0;
  for (int attempt = 0; checked < 200 && attempt < 5000; ++attempt) {
    Polygon obj = randomObject(rng);
    std::vector<Obstacle> obs = randomObstacles(rng);
    Pose2 from{0.15 * u(rng), 0.15 * u(rng), kPi * u(rng)};
    if (overlapsAt(obj, from, screwTranslation({}), 0.0, obs)) continue;
    ScrewMotion m = randomScrew(rng, Vec2{from.x, from.y});
    auto toc = firstContact(obj, from, m, obs);
    if (!toc) continue;
    ++checked;
    Pose2 at = applyScrew(from, m, toc->t);
    Polygon placed = transformed(obj, at);
    const CollisionContact& c = toc->contact.contact;
    // The point is on both boundaries: on the object's edge/vertex and on the obstacle's.
    LoopSet ol = flattenLoops(placed);
    const Obstacle* ob = nullptr;
    for (const Obstacle& o : obs)
      if (o.id == c.obstacle_id) ob = &o;
    ASSERT_NE(ob, nullptr);
    LoopSet bl = flattenLoops(ob->polygon);
    if (c.type == 'B') {
      EXPECT_LT(norm(ol.v[c.vertex] - c.point), 1e-9);
      EXPECT_LT(pointSegmentDistance(c.point, bl.v[c.edge], bl.v[bl.next[c.edge]]), 1e-9);
    } else {
      EXPECT_LT(norm(bl.v[c.vertex] - c.point), 1e-9);
      EXPECT_LT(pointSegmentDistance(c.point, ol.v[c.edge], ol.v[ol.next[c.edge]]), 1e-9);
    }
    // The object point moves against the normal at the contact (it was entering).
    Vec2 local = inverseTransformPoint(at, c.point);
    Vec2 v = screwVelocity(transformPoint(at, local), m, 0.0);  // velocity of the point where it is now
    EXPECT_LE(dot(v, toc->contact.normal), 1e-9 * (1 + norm(v)));
  }
  EXPECT_EQ(checked, 200);
}
