// The §3.4 sensor-resolution check (core/exec/resolution_check.h).
#include "core/exec/resolution_check.h"

#include <gtest/gtest.h>

using namespace lcnp;

TEST(ResolutionCheck, FlagsCloseWaypointsAndCellsNearerAWallThanTheSensingRadius) {
  OccupancyGrid g(GridSpec{60, 60, 4, {0, 0, 0.6, 0.6}});  // 1 cm cells
  for (int k = 0; k < 4; ++k)
    for (int i = 0; i < 60; ++i) g.set({i, 10, k}, true);  // a wall along row 10 (y in [0.10, 0.11])
  PlannedPath p;
  p.found = true;
  for (int i = 5; i <= 40; ++i) p.cells.push_back({i, 12, 0});  // one free row between it and the wall
  p.waypoints = {{0.055, 0.125, 0}, {0.30, 0.125, 0}, {0.31, 0.125, 0}, {0.405, 0.125, 0}};
  ErrorModel e;
  e.position = 0.01;
  ResolutionReport r = sensorResolutionCheck(g, p, e);
  EXPECT_DOUBLE_EQ(r.resolution, 0.02);
  EXPECT_EQ(r.close_waypoints, std::vector<int>{2});  // 1 cm after the previous one
  EXPECT_EQ(r.cells_below, 0);  // 1.5 cm from the cell centre to the wall: not below a 1 cm radius
  e.position = 0.02;
  r = sensorResolutionCheck(g, p, e);
  EXPECT_EQ(r.cells_below, r.cells);  // every cell is nearer the wall than 2 cm
  EXPECT_FALSE(r.ok());
  e.position = 0.001;
  EXPECT_TRUE(sensorResolutionCheck(g, p, e).ok());
}
