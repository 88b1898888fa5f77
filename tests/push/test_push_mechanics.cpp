// Properties of the pushing mechanics (§4.2.1) that hold whatever the oracle says: symmetry, Mason's
// voting rule, force/moment balance at the solved ICR, minimum frictional power, the cone edge,
// slip-off, step-size independence and determinism.
#include "core/push/icr.h"
#include "core/push/push.h"
#include "core/push/push_model.h"
#include "core/push/support.h"
#include "tests/push/random_cases.h"

#include <gtest/gtest.h>

using namespace lcnp;
using namespace lcnp::test;

namespace {

Loop square(double h) { return {{-h, -h}, {h, -h}, {h, h}, {-h, h}}; }

Polygon polygonOf(const Loop& l) {
  Polygon p;
  p.outer = l;
  return p;
}

// The L-shape of the benchmark: 1 in × 3 in arms, centred on its centroid.
Loop lShape() {
  const double in = 0.0254;
  Polygon p;
  p.outer = {{0, 0}, {3 * in, 0}, {3 * in, in}, {in, in}, {in, 3 * in}, {0, 3 * in}};
  return centredOnCentroid(p).outer;
}

struct InstantCase {
  FrictionModel fm;
  Vec2 c, n, u, com;
  double mu;
};

InstantCase randomInstant(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u01(0, 1);
  RandomCase rc = randomCase(rng, static_cast<int>(u01(rng) * 2) % 2);
  const PushModel m = makePushModel(rc.outline, rc.support, rc.mu_c, 0.0);
  const int e = std::uniform_int_distribution<int>(0, static_cast<int>(m.edges.size()) - 1)(rng);
  const auto& E = m.edges[e];
  InstantCase ic;
  ic.fm = m.friction;
  ic.c = E.a + (0.05 + 0.9 * u01(rng)) * E.len * E.t;
  ic.n = E.n;
  ic.u = rotate(E.n, (2 * u01(rng) - 1) * degToRad(80));
  ic.com = m.centre_of_friction;
  ic.mu = rc.mu_c;
  return ic;
}

} // namespace

TEST(PushSupport, HullForcesPutTheCentreOfPressureAtTheCentroid) {
  const SupportSet sq = hullSupport(polygonOf(square(0.05)));
  ASSERT_EQ(sq.points.size(), 4u);
  for (double w : sq.weights) EXPECT_NEAR(w, 0.25, 1e-12);
  const Polygon l = polygonOf(lShape());
  const SupportSet s = hullSupport(l);
  Vec2 cop{};
  double sum = 0;
  for (size_t i = 0; i < s.points.size(); ++i) cop += s.weights[i] * s.points[i], sum += s.weights[i];
  EXPECT_NEAR(sum, 1.0, 1e-12);
  EXPECT_NEAR(cop.x, 0.0, 1e-12);
  EXPECT_NEAR(cop.y, 0.0, 1e-12);
}

TEST(PushSupport, Random3TrianglesContainTheCentroidAndRedraw) {
  std::mt19937_64 rng(7);
  const Polygon l = polygonOf(lShape());
  const double dmax = maxRadius(l);
  SupportSet prev;
  for (int k = 0; k < 200; ++k) {
    const SupportSet s = random3Support(l, rng);
    ASSERT_EQ(s.points.size(), 3u);
    Vec2 cop{};
    for (int i = 0; i < 3; ++i) {
      EXPECT_GT(s.weights[i], 0.0);
      EXPECT_LT(norm(s.points[i]), dmax);
      cop += s.weights[i] * s.points[i];
    }
    EXPECT_LT(norm(cop), 1e-12);
    if (k > 0) EXPECT_FALSE(s.points[0] == prev.points[0]);
    prev = s;
  }
}

TEST(PushMechanics, SymmetricObjectPushedThroughCentreTranslates) {
  const PushModel m = makePushModel(square(0.05), hullSupport(polygonOf(square(0.05))), 0.3, 0.0);
  PushAction a{{0.2, 0.1}, {0.0, 0.04}};  // hits the bottom edge's midpoint after 1 cm
  const FreePushResult r = pushFree(m, {0.2, 0.16, 0.0}, a);
  EXPECT_EQ(r.result.mode, ContactMode::Stick);
  EXPECT_NEAR(r.result.after.theta, 0.0, 1e-12);
  EXPECT_NEAR(r.result.after.x, 0.2, 1e-12);
  EXPECT_NEAR(r.result.after.y, 0.16 + 0.03, 1e-12);
  EXPECT_NEAR(r.result.pusher_travel, 0.03, 1e-12);
  EXPECT_EQ(votingRuleSense({0, -0.05}, {0, 1}, {0, 1}, 0.3, {0, 0}), 0);  // a tie: translation
}

TEST(PushMechanics, RotationSenseAgreesWithVotingRule) {
  std::mt19937_64 rng(11);
  int checked = 0;
  for (int k = 0; k < 400; ++k) {
    const InstantCase ic = randomInstant(rng);
    const ContactSolution s = solveFaceContact(ic.fm, ic.c, ic.n, ic.u, ic.mu, {});
    ASSERT_NE(s.kind, ContactKind::None);
    const int vote = votingRuleSense(ic.c, ic.n, ic.u, ic.mu, ic.com, 1e-6);
    if (vote == 0 || std::abs(s.omega) * ic.fm.size < 1e-6) continue;  // near a tie
    EXPECT_EQ(vote, s.omega > 0 ? 1 : -1) << "case " << k;
    ++checked;
  }
  EXPECT_GT(checked, 300);
}

TEST(PushMechanics, ForceAndMomentBalanceAtSolvedIcr) {
  std::mt19937_64 rng(12);
  for (int k = 0; k < 300; ++k) {
    const InstantCase ic = randomInstant(rng);
    const ContactSolution s = solveFaceContact(ic.fm, ic.c, ic.n, ic.u, ic.mu, {});
    // Friction of each support from the solved twist; with the contact force they must balance. A
    // support the ICR sits on (a pivot) carries whatever force balances, within its friction disc.
    Vec2 f = s.force;
    double mc = 0, scale = 0;
    int pivot = -1;
    for (size_t i = 0; i < ic.fm.points.size(); ++i) {
      const Vec2 r = ic.fm.points[i] - ic.c;
      const Vec2 v = s.vc + s.omega * perpLeft(r);
      scale += ic.fm.a[i];
      if (norm(v) < 1e-7 * norm(s.vc)) {
        pivot = static_cast<int>(i);
        continue;
      }
      const Vec2 fi = (-ic.fm.a[i] / norm(v)) * v;
      f += fi;
      mc += cross(r, fi);
    }
    if (pivot >= 0) {
      const Vec2 fk = -f;
      EXPECT_LE(norm(fk), ic.fm.a[pivot] * (1 + 1e-6)) << "case " << k;
      mc += cross(ic.fm.points[pivot] - ic.c, fk);
      f = {};
    }
    EXPECT_LT(norm(f), 1e-8 * scale) << "case " << k;
    EXPECT_LT(std::abs(mc), 1e-8 * scale * ic.fm.size) << "case " << k;
    // The contact force lies in the friction cone (on its edge when sliding).
    const Vec2 t{ic.n.y, -ic.n.x};
    const double ang = std::atan2(dot(s.force, t), dot(s.force, ic.n));
    EXPECT_LE(std::abs(ang), std::atan(ic.mu) + 1e-8);
    if (s.kind == ContactKind::Slide) {
      EXPECT_NEAR(std::abs(ang), std::atan(ic.mu), 1e-8);
      EXPECT_LT(s.slip * s.side, 1e-12);  // the object slips against the friction force
      EXPECT_NEAR(dot(s.vc, ic.n), dot(ic.u, ic.n), 1e-12);
    }
  }
}

TEST(PushMechanics, MomentBalanceIcrMinimisesFrictionalPower) {
  std::mt19937_64 rng(13);
  for (int k = 0; k < 200; ++k) {
    const InstantCase ic = randomInstant(rng);
    const ContactSolution s = solveStick(ic.fm, ic.c, ic.u, {});
    auto power = [&](double w) {
      double p = 0;
      for (size_t i = 0; i < ic.fm.points.size(); ++i) p += ic.fm.a[i] * norm(ic.u + w * perpLeft(ic.fm.points[i] - ic.c));
      return p;
    };
    const double p0 = power(s.omega);
    for (double d : {1e-3, 1e-2, 0.1, 1.0, 10.0}) {
      EXPECT_LE(p0, power(s.omega + d) + 1e-13) << "case " << k;
      EXPECT_LE(p0, power(s.omega - d) + 1e-13) << "case " << k;
    }
  }
}

TEST(PushMechanics, StickInsideMotionConeSlideOutside) {
  const Loop l = lShape();
  const PushModel m = makePushModel(l, hullSupport(polygonOf(l)), 0.25, 0.0);
  const auto& E = m.edges[0];
  const Vec2 c = E.a + 0.3 * E.len * E.t;
  double lo, hi;
  motionCone(m.friction, c, E.n, 0.25, {}, &lo, &hi);
  ASSERT_LT(lo, hi);
  const Vec2 t{E.n.y, -E.n.x};
  auto dir = [&](double psi) { return std::cos(psi) * E.n + std::sin(psi) * t; };
  for (double psi : {lo + 1e-4, 0.5 * (lo + hi), hi - 1e-4})
    EXPECT_EQ(solveFaceContact(m.friction, c, E.n, dir(psi), 0.25, {}).kind, ContactKind::Stick);
  const ContactSolution above = solveFaceContact(m.friction, c, E.n, dir(hi + 1e-4), 0.25, {});
  const ContactSolution below = solveFaceContact(m.friction, c, E.n, dir(lo - 1e-4), 0.25, {});
  EXPECT_EQ(above.kind, ContactKind::Slide);
  EXPECT_EQ(above.side, 1);
  EXPECT_EQ(below.kind, ContactKind::Slide);
  EXPECT_EQ(below.side, -1);
  // Just outside the cone the sliding motion equals the cone edge's sticking motion (continuity).
  EXPECT_NEAR(above.psi, hi, 1e-9);
  // The chains of Fig. 4-8 span the same motion cone, to within one sample.
  const auto chains = icrLociChains(m.friction, c, E.n, 0.25, 721);
  ASSERT_FALSE(chains.empty());
  double cmin = 10, cmax = -10;
  for (const auto& ch : chains)
    for (const auto& p : ch) cmin = std::min(cmin, p.psi), cmax = std::max(cmax, p.psi);
  EXPECT_NEAR(cmin, lo, kPi / 721 + 1e-9);
  EXPECT_NEAR(cmax, hi, kPi / 721 + 1e-9);
}

TEST(PushMechanics, SlipOffStopsTheObject) {
  const PushModel m = makePushModel(square(0.05), hullSupport(polygonOf(square(0.05))), 0.1, 0.0);
  const Pose2 pose{0.2, 0.2, 0.0};
  // Near the right end of the bottom edge, leaning right: the pusher slides off the corner.
  const Vec2 start{0.24, 0.14};
  const Vec2 dir = normalized(Vec2{0.8, 1.0});
  const FreePushResult a = pushFree(m, pose, {start, 0.04 * dir});
  const FreePushResult b = pushFree(m, pose, {start, 0.08 * dir});
  EXPECT_TRUE(a.result.slipped_off);
  EXPECT_TRUE(b.result.slipped_off);
  EXPECT_EQ(a.result.mode, ContactMode::Slide);
  EXPECT_NEAR(a.result.after.x, b.result.after.x, 1e-12);
  EXPECT_NEAR(a.result.after.y, b.result.after.y, 1e-12);
  EXPECT_NEAR(a.result.after.theta, b.result.after.theta, 1e-12);
  EXPECT_LT(a.result.pusher_travel, 0.04);
  // A round pusher rolls round the corner before it leaves.
  const PushModel md = makePushModel(square(0.05), hullSupport(polygonOf(square(0.05))), 0.1, 0.005);
  const FreePushResult d = pushFree(md, pose, {start - Vec2{0, 0.005}, 0.08 * dir});
  EXPECT_TRUE(d.result.slipped_off);
  EXPECT_GT(d.result.pusher_travel, 0.0);
}

TEST(PushMechanics, MissingTheObjectMovesNothing) {
  const PushModel m = makePushModel(square(0.05), hullSupport(polygonOf(square(0.05))), 0.3, 0.0);
  const FreePushResult r = pushFree(m, {0.2, 0.2, 0.3}, {{0.0, 0.0}, {0.05, 0.0}});
  EXPECT_FALSE(r.result.contact);
  EXPECT_EQ(r.result.mode, ContactMode::None);
  EXPECT_EQ(r.result.after.x, 0.2);
  EXPECT_EQ(r.result.after.theta, 0.3);
}

TEST(PushMechanics, HalvingTheStepChangesA2cmPushByLessThan10um) {
  const Loop l = lShape();
  std::mt19937_64 rng(5);
  for (double radius : {0.0, 0.004}) {
    const PushModel m = makePushModel(l, hullSupport(polygonOf(l)), 0.3, radius);
    for (int k = 0; k < 40; ++k) {
      const Pose2 pose{0.2, 0.2, 0.7};
      const PushAction a = aimedPush(rng, l, pose, radius, degToRad(60), 0.02);
      FreePushOptions o1, o2;  // the default step and half of it
      o2.step = 0.5 * o1.step;
      const Pose2 p1 = pushFree(m, pose, a, o1).result.after, p2 = pushFree(m, pose, a, o2).result.after;
      EXPECT_LT(std::hypot(p1.x - p2.x, p1.y - p2.y), 1e-5) << k;
      EXPECT_LT(std::abs(p1.theta - p2.theta) * 0.05, 1e-5) << k;
    }
  }
}

TEST(PushMechanics, SimulatePushIsDeterministicForASeed) {
  PushEnvironment env;
  env.object = polygonOf(lShape());
  PushParams p;
  p.support.kind = SupportKind::Random3;
  const Pose2 pose{0.2, 0.2, 0.0};
  const PushAction a{{0.21, 0.15}, {0.0, 0.05}};
  std::mt19937_64 r1(42), r2(42), r3(43);
  const PushResult x = simulatePush(env, pose, a, p, r1), y = simulatePush(env, pose, a, p, r2);
  const PushResult z = simulatePush(env, pose, a, p, r3);
  ASSERT_TRUE(x.contact);
  EXPECT_EQ(x.after.x, y.after.x);
  EXPECT_EQ(x.after.y, y.after.y);
  EXPECT_EQ(x.after.theta, y.after.theta);
  EXPECT_NE(x.after.theta, z.after.theta);  // a different seed draws a different support
}

TEST(PushMechanics, StartInsideTheObjectIsReportedNotSimulated) {
  const PushModel m = makePushModel(square(0.05), hullSupport(polygonOf(square(0.05))), 0.3, 0.0);
  const FreePushResult r = pushFree(m, {0.2, 0.2, 0.0}, {{0.2, 0.2}, {0.02, 0.0}});
  EXPECT_TRUE(r.start_inside);
  EXPECT_FALSE(r.result.contact);
}

TEST(PushMechanics, ExternalContactForcesJoinTheMomentBalance) {
  // Penalty contact forces enter the ICR solve as an external wrench: the balance must include it.
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> u01(-1, 1);
  int sliding = 0;
  for (int k = 0; k < 200; ++k) {
    const InstantCase ic = randomInstant(rng);
    double scale = 0;
    for (double a : ic.fm.a) scale += a;
    Wrench ext;
    ext.force = {0.2 * scale * u01(rng), 0.2 * scale * u01(rng)};
    ext.moment = 0.2 * scale * ic.fm.size * u01(rng);
    const ContactSolution s = solveFaceContact(ic.fm, ic.c, ic.n, ic.u, ic.mu, ext);
    if (s.kind == ContactKind::None) continue;
    sliding += s.kind == ContactKind::Slide;
    Vec2 f = s.force + ext.force;
    double mc = ext.moment - cross(ic.c, ext.force);
    int pivot = -1;
    for (size_t i = 0; i < ic.fm.points.size(); ++i) {
      const Vec2 r = ic.fm.points[i] - ic.c;
      const Vec2 v = s.vc + s.omega * perpLeft(r);
      if (norm(v) < 1e-7 * norm(s.vc)) {
        pivot = static_cast<int>(i);
        continue;
      }
      const Vec2 fi = (-ic.fm.a[i] / norm(v)) * v;
      f += fi;
      mc += cross(r, fi);
    }
    if (pivot >= 0) {
      EXPECT_LE(norm(f), ic.fm.a[pivot] * (1 + 1e-6)) << "case " << k;
      mc += cross(ic.fm.points[pivot] - ic.c, -f);
      f = {};
    }
    EXPECT_LT(norm(f), 1e-8 * scale) << "case " << k;
    EXPECT_LT(std::abs(mc), 1e-8 * scale * ic.fm.size) << "case " << k;
  }
  EXPECT_GT(sliding, 20);
}
