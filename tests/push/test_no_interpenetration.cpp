// simulatePush among clutter: after 10,000 random pushes per contact-response method the object never
// ends a push inside an obstacle, and a global contact graph kept across the pushes stays consistent
// and agrees with the contacts each push reports.
#include "core/push/contact_graph.h"
#include "core/push/push.h"
#include "clutter_scenes.h"

#include <gtest/gtest.h>

#include <set>
#include <tuple>

using namespace lcnp;
using namespace lcnp::testing_collide;

namespace {

using FeatureSet = std::set<std::tuple<std::string, char, int, int>>;
FeatureSet features(const std::vector<CollisionContact>& cs) {
  FeatureSet s;
  for (const CollisionContact& c : cs) s.insert({c.obstacle_id, c.type, c.vertex, c.edge});
  return s;
}

void runRandomPushes(ContactResponse response, uint64_t seed) {
  std::mt19937_64 rng(seed);
  int pushes = 0, withContacts = 0, blockedOrSliding = 0;
  for (int scene = 0; scene < 100; ++scene) {
    // The default integration step (0.5 mm).
    ClutterScene sc = clutterScene(rng, response, PushParams{}.step);
    const PushEnvironment& env = sc.env;
    const PushParams& params = sc.params;
    PreparedObject obj = prepareObject(env.object);
    ObstacleField field = prepareObstacles(env.obstacles);
    Pose2 pose = sc.start;
    ContactGraph graph("object");
    for (int k = 0; k < 100; ++k, ++pushes) {
      PushAction act = clutterPush(rng, sc, pose);
      PushResult r = simulatePush(env, pose, act, params, rng);
      ASSERT_FALSE(r.stalled) << "scene " << scene << " push " << k;
      ASSERT_FALSE(penetrates(obj, r.after, field, 1e-9))
          << "scene " << scene << " push " << k << " at (" << r.after.x << ", " << r.after.y << ", "
          << r.after.theta << ")";
      graph.update(obj, r.after, field, 1e-6);
      ASSERT_TRUE(graph.consistent()) << "scene " << scene << " push " << k;
      ASSERT_EQ(features(graph.collisionContacts()), features(r.collisions)) << "scene " << scene << " push " << k;
      if (!r.collisions.empty()) ++withContacts;
      if (r.jammed) ++blockedOrSliding;
      pose = r.after;
    }
  }
  EXPECT_EQ(pushes, 10000);
  // The clutter must actually be hit often, or the test proves nothing.
  EXPECT_GT(withContacts, 500);
  std::printf("%s: %d pushes, %d end in contact, %d jammed\n",
              response == ContactResponse::Sequential ? "sequential" : "penalty", pushes, withContacts,
              blockedOrSliding);
}

} // namespace

TEST(NoInterpenetration, TenThousandRandomPushesSequential) { runRandomPushes(ContactResponse::Sequential, 11); }

TEST(NoInterpenetration, TenThousandRandomPushesPenalty) { runRandomPushes(ContactResponse::Penalty, 12); }
