// Cost of continuous collision detection in a cluttered table (printed; the bound only catches a
// gross regression such as lost culling): 25 random obstacles of 5–9 vertices, an L-shaped object,
// integration-step motions (0.5 mm, small turns) from free poses.
#include "core/push/collide.h"
#include "core/push/response.h"
#include "test_collide_util.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>

using namespace lcnp;
using namespace lcnp::testing_collide;

TEST(CollideTiming, FirstContactPerStepInAClutteredScene) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 0.4572), s(-1, 1);
  std::vector<Obstacle> obs;
  for (int i = 0; i < 25; ++i) {
    Obstacle o;
    o.id = "o" + std::to_string(i);
    o.polygon.outer = randomStar(rng, 5 + i % 5, 0.01, 0.035, {u(rng), u(rng)});
    obs.push_back(o);
  }
  Polygon L = centredOnCentroid(Polygon{{{0, 0}, {0.06, 0}, {0.06, 0.02}, {0.02, 0.02}, {0.02, 0.05}, {0, 0.05}}, {}});
  PreparedObject po = prepareObject(L);
  ObstacleField f = prepareObstacles(obs);
  std::vector<Pose2> poses;
  std::vector<ScrewMotion> steps;
  while (poses.size() < 2000) {
    Pose2 p{u(rng), u(rng), kPi * s(rng)};
    Polygon placed = transformed(L, p);
    bool overlap = false;
    for (const Obstacle& o : obs) overlap = overlap || polygonsOverlap(placed, o.polygon);
    if (overlap) continue;
    poses.push_back(p);
    double a = kPi * s(rng);
    steps.push_back(screwBetween(p, Pose2{p.x + 0.0005 * std::cos(a), p.y + 0.0005 * std::sin(a), p.theta + 0.01 * s(rng)}));
  }
  int hits = 0, calls = 0;
  auto t0 = std::chrono::steady_clock::now();
  for (int rep = 0; rep < 50; ++rep)
    for (size_t i = 0; i < poses.size(); ++i, ++calls) hits += firstContact(po, poses[i], steps[i], f).has_value();
  double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() / calls;
  auto t1 = std::chrono::steady_clock::now();
  int blocked = 0;
  for (size_t i = 0; i < poses.size(); ++i)
    blocked += constrainedStep(po, poses[i], applyScrew(poses[i], steps[i], 1.0), f, nullptr).blocked;
  double ns2 = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t1).count() / poses.size();
  std::printf("firstContact: %.0f ns per 0.5 mm step (%d of %d hit); constrainedStep: %.0f ns (%d blocked)\n", ns,
              hits, calls, ns2, blocked);
  EXPECT_GT(hits, 0);
  EXPECT_LT(ns, 20000.0);
}
