#pragma once
// Editing a planned path on its grid (§4.2.7 ways 3 and 4, §3.4): rebuild segments and waypoints
// from a cell sequence, check that a path is connected and collision-free, and plan a local piece
// between two cells within an allowed set of cells at a per-cell cost (Dijkstra, 6 neighbours).
#include "core/plan/planner.h"

#include <functional>
#include <string>
#include <vector>

namespace lcnp {

/// A found path made of `cells` (6-neighbours in sequence): segments merged as the planner does,
/// waypoints x_0 = start, the cell centres where the direction turns, x_n = goal.
PlannedPath pathFromCells(const GridSpec& spec, std::vector<Cell> cells, const Pose2& start, const Pose2& goal);

/// Why the path is not a connected, collision-free path on the grid from `start` to `goal` (its
/// cells 6-neighbours in sequence, every one free, the first / last the cells of start and goal or
/// their nearest free cells, waypoints beginning at start and ending at goal), or "" when it is.
std::string pathProblem(const OccupancyGrid& grid, const PlannedPath& path, const Pose2& start, const Pose2& goal);

/// The x–y distance in cells from c to the nearest occupied cell of its θ slice (cells off the
/// grid count as occupied), searched in growing square rings up to cap (cap when none is nearer).
double cellClearance(const OccupancyGrid& grid, Cell c, int cap);

/// The cheapest path from `from` to `to` through cells for which allowed(index) holds and that are
/// free, where entering cell n costs step_cost(index of n) (≥ 1). Empty when none exists.
std::vector<Cell> localPlan(const OccupancyGrid& grid, Cell from, Cell to, const std::function<bool(size_t)>& allowed,
                            const std::function<double(size_t)>& step_cost);

} // namespace lcnp
