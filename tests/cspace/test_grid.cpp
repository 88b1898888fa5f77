#include "core/cspace/grid.h"

#include <gtest/gtest.h>

using namespace lcnp;

TEST(Grid, CellCentreFollowsConvention) {
  GridSpec s{10, 20, 6, {0, 0, 1, 2}};
  Pose2 c = s.cellCentre({2, 3, 1});
  EXPECT_NEAR(c.x, 0.25, 1e-12);
  EXPECT_NEAR(c.y, 0.35, 1e-12);
  EXPECT_NEAR(c.theta, kTwoPi / 6, 1e-12);
  auto back = s.cellOf(c);
  ASSERT_TRUE(back);
  EXPECT_EQ(*back, (Cell{2, 3, 1}));
  EXPECT_FALSE(s.cellOf({-0.01, 0.5, 0}).has_value());
  EXPECT_EQ(s.sliceOf(-1e-9), 0);               // wraps to slice 0
  EXPECT_EQ(s.sliceOf(kTwoPi - 0.1), 0);        // nearest slice wraps too
}

TEST(Grid, ContextBitsInDesignOrder) {
  GridSpec s{5, 5, 4, {0, 0, 1, 1}};
  OccupancyGrid g(s);
  Cell c{2, 2, 0};
  EXPECT_EQ(g.context(c), 0);
  g.set({3, 2, 0}, true);  // +x
  EXPECT_EQ(g.context(c), kPlusX);
  g.set({2, 1, 0}, true);  // -y
  EXPECT_EQ(g.context(c), kPlusX | kMinusY);
  g.set({2, 2, 3}, true);  // -θ wraps from k=0 to k=3
  EXPECT_EQ(g.context(c), kPlusX | kMinusY | kMinusTheta);
  // Off the grid counts as occupied.
  EXPECT_EQ(g.context({0, 0, 1}) & (kMinusX | kMinusY), kMinusX | kMinusY);
}

TEST(Grid, NearestFreeSearchesOutward) {
  GridSpec s{5, 5, 4, {0, 0, 1, 1}};
  OccupancyGrid g(s);
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      if (i != 4) g.set({i, j, 0}, true);
  auto f = g.nearestFree(Cell{0, 0, 0});
  ASSERT_TRUE(f);
  EXPECT_FALSE(g.occupied(*f));
  EXPECT_EQ(f->k == 0 ? f->i : 0, f->k == 0 ? 4 : 0);
  auto f2 = g.nearestFree(Cell{3, 2, 0});
  ASSERT_TRUE(f2);
  EXPECT_FALSE(g.occupied(*f2));
}
