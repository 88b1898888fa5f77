// The contact graph: records reachable globally and per body, added and deleted as contacts form and
// break, penalty forces kept on records that persist.
#include "core/push/contact_graph.h"
#include "test_collide_util.h"

#include <gtest/gtest.h>

#include <algorithm>

using namespace lcnp;
using namespace lcnp::testing_collide;

namespace {
struct Fixture {
  PreparedObject obj = prepareObject(square(0.1));
  // A short wall: its left face x = 0.2 spans y ∈ [−0.06, 0.06].
  ObstacleField field = prepareObstacles({boxObstacle("wall", 0.2, -0.06, 0.3, 0.06),
                                          boxObstacle("far", 1.0, 1.0, 1.1, 1.1)});
};
}

TEST(ContactGraph, FlushFaceGivesTwoTypeBContactsOnBothBodies) {
  Fixture f;
  ContactGraph g("block");
  g.update(f.obj, Pose2{0.15, 0, 0}, f.field, 1e-7);
  ASSERT_EQ(g.contacts().size(), 2u);
  EXPECT_TRUE(g.consistent());
  for (const ContactRecord& r : g.contacts()) {
    EXPECT_EQ(r.geometry.contact.type, 'B');
    EXPECT_EQ(r.geometry.contact.obstacle_id, "wall");
  }
  EXPECT_EQ(g.contactsOf("block").size(), 2u);
  EXPECT_EQ(g.contactsOf("wall").size(), 2u);
  EXPECT_TRUE(g.contactsOf("far").empty());
  auto ids = g.contactsOf("block");
  std::sort(ids.begin(), ids.end());
  auto wids = g.contactsOf("wall");
  std::sort(wids.begin(), wids.end());
  EXPECT_EQ(ids, wids);
}

TEST(ContactGraph, ContactsBreakWhenThePointLeavesTheEdge) {
  Fixture f;
  ContactGraph g;
  g.update(f.obj, Pose2{0.15, 0, 0}, f.field, 1e-7);
  ASSERT_EQ(g.contacts().size(), 2u);
  // Give the lower contact (vertex 1) a force; it must survive the slide.
  int lower = -1;
  for (const ContactRecord& r : g.contacts())
    if (r.geometry.contact.vertex == 1) lower = r.id;
  ASSERT_GE(lower, 0);
  g.find(lower)->f_n = 0.25;
  // Slide up 4 cm: the top-right vertex (now at y = 0.09) leaves the wall's edge (which ends at 0.06),
  // the wall's corner (0.2, 0.06) now lies on the block's right edge (type A).
  int removed = g.update(f.obj, Pose2{0.15, 0.04, 0}, f.field, 1e-7);
  EXPECT_EQ(removed, 1);
  EXPECT_TRUE(g.consistent());
  ASSERT_EQ(g.contacts().size(), 2u);
  bool sawA = false, sawLower = false;
  for (const ContactRecord& r : g.contacts()) {
    if (r.geometry.contact.type == 'A') {
      sawA = true;
      EXPECT_EQ(r.geometry.contact.edge, 1);
      EXPECT_NEAR(r.geometry.contact.point.y, 0.06, 1e-12);
    }
    if (r.id == lower) {
      sawLower = true;
      EXPECT_EQ(r.f_n, 0.25);
      EXPECT_NEAR(r.geometry.contact.point.y, -0.01, 1e-12);  // the record's point moved with the slide
    }
  }
  EXPECT_TRUE(sawA);
  EXPECT_TRUE(sawLower);
  // Away from the wall: everything breaks.
  removed = g.update(f.obj, Pose2{0.1, 0.04, 0}, f.field, 1e-7);
  EXPECT_EQ(removed, 2);
  EXPECT_TRUE(g.empty());
  EXPECT_TRUE(g.contactsOf("wall").empty());
  EXPECT_TRUE(g.contactsOf("object").empty());
  EXPECT_TRUE(g.consistent());
}

TEST(ContactGraph, AddRemoveKeepsTheIndexConsistent) {
  Fixture f;
  ContactGraph g;
  auto cs = contactsAt(f.obj, Pose2{0.15, 0, 0}, f.field, 1e-7);
  ASSERT_EQ(cs.size(), 2u);
  int a = g.add(cs[0]);
  int b = g.add(cs[1]);
  EXPECT_NE(a, b);
  EXPECT_EQ(g.add(cs[0]), a);  // the same features: refreshed, not duplicated
  EXPECT_EQ(g.contacts().size(), 2u);
  EXPECT_TRUE(g.consistent());
  g.remove(a);
  EXPECT_EQ(g.contacts().size(), 1u);
  EXPECT_EQ(g.contactsOf("wall"), std::vector<int>{b});
  EXPECT_TRUE(g.consistent());
  g.remove(a);  // removing twice is harmless
  EXPECT_TRUE(g.consistent());
  g.clear();
  EXPECT_TRUE(g.empty());
  EXPECT_TRUE(g.consistent());
  EXPECT_EQ(g.collisionContacts().size(), 0u);
}
