// Sliding along a wall (§5.4, "LCNP slides an object along a wall"): a block pushed toward and along a
// wall reaches it, keeps the contact and slides along it, with either contact-response method.
#include "core/push/collide.h"
#include "core/push/push.h"
#include "core/push/push_model.h"
#include "core/push/response.h"
#include "core/push/support.h"
#include "test_collide_util.h"

#include <gtest/gtest.h>

using namespace lcnp;
using namespace lcnp::testing_collide;

namespace {

constexpr double kSide = 0.05;
constexpr double kWallTop = 0.1;  // the wall fills y ≤ 0.1

PushEnvironment wallScene() {
  PushEnvironment env;
  env.object = square(kSide);
  Obstacle wall;
  wall.id = "wall";
  wall.polygon.outer = wallRectangle({0.0, kWallTop - 0.0127}, {0.4572, kWallTop - 0.0127}, 0.0254);
  wall.wall = Wall{{0.0, kWallTop - 0.0127}, {0.4572, kWallTop - 0.0127}, 0.0254};
  env.obstacles = {wall};
  return env;
}

bool touchesWall(const PushResult& r) {
  for (const CollisionContact& c : r.collisions)
    if (c.obstacle_id == "wall") return true;
  return false;
}

// Pushes the block from 3 mm above the wall with the pusher on its left face, aimed 25° below the
// wall's direction, in several pushes; returns the poses after each.
std::vector<PushResult> slide(ContactResponse response, double mu_wall) {
  PushEnvironment env = wallScene();
  PushParams params;
  params.response = response;
  params.mu_contact = 0.5;
  params.penalty.mu = mu_wall;
  std::mt19937_64 rng(1);
  Pose2 pose{0.1, kWallTop + 0.5 * kSide + 0.003, 0};
  std::vector<PushResult> out;
  for (int k = 0; k < 4; ++k) {
    Vec2 dir = rotate(Vec2{1, 0}, degToRad(-25));
    // Start 5 mm off the left face, aimed through the block's centre.
    Vec2 target = transformPoint(pose, Vec2{-0.5 * kSide, 0.5 * kSide * std::tan(degToRad(25))});
    PushAction act{target - 0.005 * dir, 0.03 * dir};
    PushResult r = simulatePush(env, pose, act, params, rng);
    out.push_back(r);
    pose = r.after;
  }
  return out;
}

void expectSlides(ContactResponse response, double mu_wall) {
  PushEnvironment env = wallScene();
  std::vector<PushResult> rs = slide(response, mu_wall);
  double x0 = rs.front().before.x;
  for (size_t k = 0; k < rs.size(); ++k) {
    const PushResult& r = rs[k];
    ASSERT_TRUE(r.contact) << k;
    EXPECT_FALSE(penetrates(env.object, r.after, env.obstacles, 1e-9)) << k;
    // In contact with the wall at the end of every push: the block's lowest point is on the wall.
    EXPECT_TRUE(touchesWall(r)) << "push " << k;
    Polygon placed = transformed(env.object, r.after);
    double ymin = 1;
    for (Vec2 v : placed.outer) ymin = std::min(ymin, v.y);
    EXPECT_NEAR(ymin, kWallTop, 1e-5) << k;
    // It moves along the wall (+x) about as fast as the pusher does, not stuck at the first touch.
    EXPECT_FALSE(r.jammed) << "push " << k;
    EXPECT_GT(r.pusher_travel, 0.02) << "push " << k;
    EXPECT_GT(r.after.x - r.before.x, 0.8 * r.pusher_travel * std::cos(degToRad(25))) << "push " << k;
  }
  EXPECT_GT(rs.back().after.x - x0, 0.06);
}

} // namespace

TEST(WallSlide, BlockSlidesAlongTheWallSequential) { expectSlides(ContactResponse::Sequential, 0.3); }

TEST(WallSlide, BlockSlidesAlongTheWallPenalty) { expectSlides(ContactResponse::Penalty, 0.3); }

TEST(WallSlide, ContactsReportTheWallFeatures) {
  std::vector<PushResult> rs = slide(ContactResponse::Sequential, 0.3);
  const PushResult& r = rs.back();
  ASSERT_FALSE(r.collisions.empty());
  for (const CollisionContact& c : r.collisions) {
    EXPECT_EQ(c.obstacle_id, "wall");
    EXPECT_NEAR(c.point.y, kWallTop, 1e-5);
  }
}

namespace {

// A small integrator of our own (Euler steps of the push engineer's instantaneous mechanics,
// instantPush), each step constrained by constrainedStep with the pusher as a constraint; penalty
// forces join the support friction as an external wrench. Returns the final pose; `contact` tells
// whether the wall contact held at every step after the first touch.
struct OwnLoopResult {
  Pose2 pose;
  bool kept_contact = true, touched = false, penetrated = false;
  int jammed_steps = 0;
};

OwnLoopResult ownLoop(ContactResponse response, Pose2 pose, Vec2 pusher, Vec2 dir, double travel) {
  PushEnvironment env = wallScene();
  PreparedObject obj = prepareObject(env.object);
  ObstacleField field = prepareObstacles(env.obstacles);
  SupportSet sup = hullSupport(env.object);
  PushModel model = makePushModel(env.object.outer, sup, 0.5, 0.0);
  ContactGraph graph;
  // Stiff enough that the wall's force builds to the support friction's size (μ m g = 0.5 N) within a
  // few steps of 0.5 mm: K_n l_c h = 0.025 N per step of incipient motion into the wall.
  PenaltyParams pen;
  pen.k_n = 1e4;
  pen.k_t = 2.5e3;
  const double h = 0.0005;
  OwnLoopResult out;
  for (double s = 0; s < travel; s += h) {
    Wrench ext;
    if (response == ContactResponse::Penalty) {
      for (const PointForce& f : penaltyForces(graph)) {
        Vec2 q = inverseTransformPoint(pose, f.point), F = rotate(f.force, -pose.theta);
        ext.force += F;
        ext.moment += cross(q, F);
      }
    }
    InstantPush ip = instantPush(model, pose, pusher, dir, ext);
    Vec2 next = pusher + h * dir;
    if (ip.kind == ContactKind::None) {
      ++out.jammed_steps;
      pusher = next;
      continue;
    }
    Pose2 target{pose.x + h * ip.velocity.x, pose.y + h * ip.velocity.y, pose.theta + h * ip.omega};
    Vec2 n = ip.feature.kind == FeatureKind::Edge ? rotate(model.edges[ip.feature.index].n, pose.theta) : dir;
    if (response == ContactResponse::Penalty) updatePenaltyForces(graph, screwBetween(pose, target), pen);
    StepOutcome o = constrainedStep(obj, pose, target, field, &graph, PusherStep{pusher, next, n});
    pose = o.pose;
    pusher = next;
    // Keep the tip on the pushed face to integration accuracy (Euler steps drift by O(h²)); a tip
    // left deeper inside would mean the object did not give way: a jam.
    if (ip.feature.kind == FeatureKind::Edge) {
      const PushModel::Edge& e = model.edges[ip.feature.index];
      Vec2 a = transformPoint(pose, e.a), nn = rotate(e.n, pose.theta);
      double depth = dot(pusher - a, nn);
      // A small gap (the object ran ahead of the tip) closes within the next step.
      if (depth > 1e-6) ++out.jammed_steps;
      else if (depth > -h) pusher = pusher - depth * nn;
    }
    if (penetrates(obj, pose, field, 1e-9)) out.penetrated = true;
    bool wall = !o.contacts.empty();
    if (wall) out.touched = true;
    else if (out.touched) out.kept_contact = false;
  }
  out.pose = pose;
  return out;
}

void expectOwnLoopSlides(ContactResponse response) {
  Pose2 pose{0.1, kWallTop + 0.5 * kSide + 0.003, 0};
  Vec2 dir = rotate(Vec2{1, 0}, degToRad(-25));
  // On the left face where the push line passes through the centre: the block translates to the wall.
  Vec2 pusher = transformPoint(pose, Vec2{-0.5 * kSide, 0.5 * kSide * std::tan(degToRad(25))});
  OwnLoopResult r = ownLoop(response, pose, pusher, dir, 0.05);
  EXPECT_TRUE(r.touched);
  EXPECT_TRUE(r.kept_contact);
  EXPECT_FALSE(r.penetrated);
  EXPECT_EQ(r.jammed_steps, 0);
  Polygon placed = transformed(square(kSide), r.pose);
  double ymin = 1;
  for (Vec2 v : placed.outer) ymin = std::min(ymin, v.y);
  EXPECT_NEAR(ymin, kWallTop, 1e-5);
  EXPECT_GT(r.pose.x - pose.x, 0.035);  // slid along the wall most of the pusher's x travel (0.045)
}

} // namespace

TEST(WallSlide, OwnLoopWithPusherConstraintSlidesSequential) { expectOwnLoopSlides(ContactResponse::Sequential); }

TEST(WallSlide, OwnLoopWithPusherConstraintSlidesPenalty) { expectOwnLoopSlides(ContactResponse::Penalty); }
