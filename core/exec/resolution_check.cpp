#include "core/exec/resolution_check.h"

#include <cmath>

namespace lcnp {

ResolutionReport sensorResolutionCheck(const OccupancyGrid& grid, const PlannedPath& path, const ErrorModel& sensing) {
  ResolutionReport r;
  r.resolution = 2 * sensing.position;
  r.waypoints = int(path.waypoints.size());
  for (size_t i = 1; i < path.waypoints.size(); ++i) {
    const Pose2 &a = path.waypoints[i - 1], &b = path.waypoints[i];
    if (std::hypot(b.x - a.x, b.y - a.y) < r.resolution) r.close_waypoints.push_back(int(i));
  }
  const double cell = std::min(grid.spec.dx(), grid.spec.dy());
  const int cap = std::max(1, int(std::ceil(sensing.position / cell)) + 1);
  r.cells = int(path.cells.size());
  for (const Cell& c : path.cells)
    if (clearanceOf(grid, {c}, cap) < sensing.position) ++r.cells_below;
  return r;
}

nlohmann::json toJson(const ResolutionReport& r) {
  return {{"resolution_m", r.resolution}, {"waypoints", r.waypoints}, {"close_waypoints", r.close_waypoints},
          {"cells", r.cells}, {"cells_below_resolution", r.cells_below}, {"ok", r.ok()}};
}

} // namespace lcnp
