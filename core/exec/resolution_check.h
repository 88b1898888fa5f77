#pragma once
// The sensor-resolution check of §3.4 (Fig. 3-13): with a large sensing error the trajectory
// controller may believe it has passed waypoints it has not. "The nominal path also contains turns
// and intermediate points that are below the given sensor resolution … these can be checked with
// geometric computations." Here: (1) waypoints closer to the previous one than the sensing ball's
// diameter (the reading cannot tell them apart); (2) path cells nearer an occupied cell of their
// slice than the sensing radius (geometry below the resolution: the estimate may place the object
// on the other side of it).
#include "core/exec/verify.h"

#include <nlohmann/json.hpp>

#include <vector>

namespace lcnp {

struct ResolutionReport {
  double resolution = 0;              // the sensing ball's diameter, metres
  std::vector<int> close_waypoints;   // i: waypoint i is within `resolution` (x–y) of waypoint i − 1
  int waypoints = 0;
  int cells = 0;
  int cells_below = 0;                // path cells whose clearance is below the sensing radius
  bool ok() const { return close_waypoints.empty() && cells_below == 0; }
};

ResolutionReport sensorResolutionCheck(const OccupancyGrid& grid, const PlannedPath& path, const ErrorModel& sensing);

nlohmann::json toJson(const ResolutionReport& r);

} // namespace lcnp
