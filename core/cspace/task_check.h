#pragma once
// Is a task well posed on its scene's grid? Its start and goal are free (the object placed there
// overlaps no obstacle and the pose's cell of the scene's C-space grid is free) and joined by free
// cells through the 6-neighbourhood (θ wrapping): the connectivity the grid planner needs (§4.2.4).
// The check behind `lcnp tasks --check` and the library's generator (assets/environments/generate.py).
#include "core/cspace/grid.h"
#include "core/scene/scene.h"
#include "core/util/cancel.h"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace lcnp {

/// Connected components of the free cells (6-neighbourhood, θ wraps): one id per cell, 0 for an
/// occupied cell, 1..count for the free ones.
struct FreeComponents {
  std::vector<uint32_t> id;  // spec.cellCount() entries, GridSpec::index order
  uint32_t count = 0;
};
FreeComponents freeComponents(const OccupancyGrid& grid);

struct TaskCheck {
  std::string task, object, label;
  std::vector<std::string> start_hits, goal_hits;  // obstacles the object overlaps there
  bool start_cell_free = false, goal_cell_free = false;
  bool connected = false;  // start and goal cells in one free component
  double check_ms = 0;     // C-space build (when this task's object's was built for it) and lookup
  bool ok() const { return start_hits.empty() && goal_hits.empty() && start_cell_free && goal_cell_free && connected; }
  /// "free, connected", or every reason it is not ("start overlaps wall-a; goal cell occupied; ...").
  std::string verdict() const;
};

/// Checks every task of the scene on its own grid (scene.grid over scene.workspace), one C-space
/// build per object. progress(done_tasks, total) after each task; cancel is polled between tasks.
std::vector<TaskCheck> checkSceneTasks(const Scene& scene, const std::function<void(int, int)>& progress = {},
                                       const CancelToken& cancel = {});

} // namespace lcnp
