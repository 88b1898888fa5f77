#pragma once
// The accessibility relation of §4.2.7 (Fig. 4-33): the planner assumes every free 6-neighbour of a
// cell can be reached from it. Here that is tried: from the centre of a cell the local controller of
// its context aims at the neighbour's centre, under the world's error models, for at most T pushes
// (the thesis: adjacent states were always accessible with T ≤ 10, the Lynch–Mason controllability
// argument). The improvement loop can use it to mark only the cells of a trouble segment from which
// the path's next cell is not accessible (ImproveOptions::accessibility).
#include "core/exec/verify.h"

#include <nlohmann/json.hpp>

#include <vector>

namespace lcnp {

struct AccessOptions {
  int max_pushes = 10;     // T
  int trials = 3;          // seeded runs per pair, seeds first_seed …
  uint64_t first_seed = 1;
  /// Accessible when at least this fraction of the trials reached the neighbour within T.
  double min_reached = 0.5;
};

/// One cell → neighbour pair.
struct CellAccess {
  Cell from, to;
  int dir = -1;            // 0..5 (+x −x +y −y +θ −θ), -1 when not a 6-neighbour
  int trials = 0;
  int reached = 0;         // trials whose true pose entered `to` within T pushes
  int within = 0;          // … never leaving the two cells on the way (the thesis's stronger form)
  double mean_pushes = 0;  // over the trials that reached it
  bool accessible = false;
};

/// Tries the pair (the world must be a SimWorld: its pose is set to the centre of `from`).
CellAccess cellAccess(const OccupancyGrid& grid, ControllerLibrary& library, const SeededWorldFactory& world,
                      Cell from, Cell to, const EngineParams& params, const AccessOptions& opt);

struct AccessReport {
  std::vector<CellAccess> pairs;
  int accessible = 0;
  double fraction() const { return pairs.empty() ? 1.0 : double(accessible) / pairs.size(); }
  /// The `from` cells of the pairs that are not accessible, each once.
  std::vector<Cell> inaccessibleCells() const;
};

/// Every cell of the trouble segments against the next cell of the path (what the planner assumed).
AccessReport troubleAccess(const OccupancyGrid& grid, ControllerLibrary& library, const SeededWorldFactory& world,
                           const PlannedPath& path, const std::vector<int>& trouble, const EngineParams& params,
                           const AccessOptions& opt);
/// Fig. 4-33 at the given cells: each against all its free 6-neighbours.
AccessReport neighbourAccess(const OccupancyGrid& grid, ControllerLibrary& library, const SeededWorldFactory& world,
                             const std::vector<Cell>& cells, const EngineParams& params, const AccessOptions& opt);

nlohmann::json toJson(const AccessReport& r, bool with_pairs = false);

} // namespace lcnp
