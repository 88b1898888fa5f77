#pragma once
// Grid planner (§4.2.4): breadth-first or best-first search over the 2+1D occupancy grid with the
// 6 orthogonal neighbours (θ wraps). The path comes back as cells, merged into long segments of one
// direction, and as the waypoints x_0 … x_n that the local controllers follow (§3.2.1).
#include "core/cspace/grid.h"
#include "core/util/cancel.h"

#include <cstdint>
#include <string>
#include <vector>

namespace lcnp {

enum class SearchKind { BreadthFirst, BestFirst };
const char* searchKindName(SearchKind k);  // "bfs", "best"
/// Parses "bfs" / "best" (also "breadth-first", "best-first"); false when unknown.
bool parseSearchKind(const std::string& s, SearchKind& out);

/// Cost marks for path improvement (§4.2.7), one byte per cell (GridSpec::index order).
/// kMarkPassable on an occupied cell lets the search through it (way 2 of §4.2.7: contact with the
/// wall is welcome there); on a free cell it means nothing.
enum CellMark : uint8_t { kMarkNone = 0, kMarkGray = 1, kMarkPreferred = 2, kMarkPassable = 3 };

struct PlanOptions {
  SearchKind kind = SearchKind::BreadthFirst;
  /// Optional marks (spec.cellCount() entries). Preferred cells cost `preferred_cost` per step
  /// instead of 1 in best-first search and win ties in breadth-first path extraction. When any cell
  /// is gray the search is a cost search (A*, whatever `kind`; with kind = BreadthFirst preferred and
  /// passable cells then count as ordinary steps) in which stepping into a gray cell costs
  /// `gray_cost` on top of its step.
  const std::vector<uint8_t>* marks = nullptr;
  double preferred_cost = 0.5;
  /// Extra cost of a gray cell, in ordinary steps. ≤ 0 (the default) means "dearer than any path
  /// that avoids gray" (cellCount × the dearest step): the search takes a path with no gray cell
  /// whenever one exists, else the one through the fewest gray cells, and the shortest among those.
  /// A finite value (e.g. 200) trades gray cells against detours: one gray cell is worth that many
  /// extra steps.
  double gray_cost = 0;
  /// Step cost of a passable occupied cell in best-first search (breadth-first counts it as 1).
  double passable_cost = 1.0;
  CancelToken cancel;  // polled; a cancelled search returns found = false, reason "cancelled"
};

/// A maximal run of moves in one direction (dir in context-bit order 0..5: +x −x +y −y +θ −θ).
struct PathSegment {
  int dir = 0;
  Cell from, to;
  int steps = 0;
};

struct PlannedPath {
  bool found = false;
  std::string reason;              // why not found (empty when found)
  Cell start_cell, goal_cell;      // the cells searched from/to (nearest free when snapped)
  bool start_snapped = false, goal_snapped = false;
  bool used_gray = false;          // the path goes through gray cells (gray_cells > 0)
  int gray_cells = 0;              // gray cells on the path (ends included)
  int passable_cells = 0;          // occupied cells on the path, let through by kMarkPassable
  std::vector<Cell> cells;         // start_cell … goal_cell, each a 6-neighbour of the next
  std::vector<PathSegment> segments;
  /// x_0 = the start pose, x_n = the goal pose, in between the cell centres where the direction turns.
  std::vector<Pose2> waypoints;
  size_t expanded = 0;             // cells taken off the fringe
  double ms = 0;                   // wall time of the search
};

/// Plans from `start` to `goal`. A pose whose cell is occupied starts/ends at the nearest free cell;
/// a pose off the grid or a grid with no connecting free path gives found = false with a reason.
PlannedPath planPath(const OccupancyGrid& grid, const Pose2& start, const Pose2& goal, const PlanOptions& opt = {});

/// Merges a cell path into segments of one direction (cells must be 6-neighbours in sequence).
std::vector<PathSegment> mergeSegments(const GridSpec& spec, const std::vector<Cell>& cells);

/// Direction index (0..5) taking a to its neighbour b, or -1 when they are not 6-neighbours.
int neighbourDirection(const GridSpec& spec, Cell a, Cell b);

/// Slices between k and k2 the short way round (θ wraps).
int thetaSteps(const GridSpec& spec, int k, int k2);

/// Where a reported pose stands on a nominal path (§5.3.3's planner query): the nearest path cell
/// (squared cell distance, θ wrapping) and the segment of the path the object must follow next.
struct PathPlace {
  size_t path_cell = 0;       // index into path.cells
  double distance_cells = 0;  // to that cell (0 on the path)
  bool at_goal = false;       // the nearest cell is the last
  int segment = -1;           // the segment covering it (-1 when the path has none)
};
/// Needs a found path with cells; a cell on a shared segment end belongs to the next segment.
PathPlace placeOnPath(const PlannedPath& path, const GridSpec& spec, Cell c);

} // namespace lcnp
