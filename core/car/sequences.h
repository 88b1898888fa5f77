#pragma once
// k–δ action sequences (§3.3.2, §4.3.1): a sequence is k actions of the r = 6 partition, each held for
// δ seconds. Integrating one gives its state change Δ = (dx, dy, dθ) in the car frame at the start,
// the same from every start pose in free space, so one forward map serves every cell. Inverting the
// map (nearest Δ to a desired motion) returns a whole sequence.
#include "core/car/car_model.h"
#include "core/control/table.h"

#include <cstdint>
#include <memory>
#include <vector>

namespace lcnp {

struct ActionSequence {
  std::vector<uint8_t> actions;  // indices into carActions()
  Pose2 delta;                   // car-frame motion of the whole sequence (θ wrapped to (−π, π])
  double length = 0;             // path length of the reference point, metres
  int reversals = 0;             // sign changes of v inside the sequence
  int first_dir = 1, last_dir = 1;  // sign of v of the first and the last action
};

/// Resolution the table is built for: the planner's cells (§4.3.1: 0.3 m × 0.3 m × 6°).
struct SequenceSpec {
  double cell_xy = 0.3;
  double cell_theta = degToRad(6.0);
  int rmax = 2;        // reversals allowed (inside one sequence, and along a planned path)
  int kmax = 3;        // largest k tried
  double delta_t = 0;  // δ in seconds; 0 = chosen from the resolution (chooseDelta)
};

/// The forward map of one k: every kept sequence and the table that inverts it.
struct SequenceTable {
  CarParams car;
  std::vector<CarAction> actions;  // the r = 6 partition
  double delta_t = 0;
  int k = 0;
  int rmax = 0;
  std::vector<ActionSequence> seqs;
  std::shared_ptr<ForwardTable> forward;  // entry action = index into seqs
  size_t raw_count = 0;   // sequences enumerated before merging equal outcomes
  int coverage = 0;       // neighbouring cells (of the 26) that some sequence reaches

  /// The sequence whose Δ is nearest `desired` (car frame) in the table's metric, or -1 for none.
  int invert(const Pose2& desired) const;
  /// Every sequence ordered by distance of its Δ to `desired` (nearest first).
  std::vector<int> ranked(const Pose2& desired) const;
};

/// δ such that one action leaves its cell: v_max·δ = max(√2·cell_xy, R_min·cell_theta).
double chooseDelta(const CarParams& car, double cell_xy, double cell_theta);

/// All sequences of 1..k actions with at most rmax reversals. Sequences whose outcomes fall in the same
/// (cell_xy/2, cell_theta/2) bin are merged, keeping the one with the fewest reversals and then the
/// shortest (this is what keeps the table size in check; r^k grows too fast otherwise); motions that
/// stay inside the start bin are dropped.
SequenceTable buildSequenceTable(const CarParams& car, int k, double delta_t, int rmax, double cell_xy, double cell_theta);

/// How many of the 26 neighbouring cells of the origin cell (car frame) some sequence ends in.
int neighbourCoverage(const std::vector<ActionSequence>& seqs, double cell_xy, double cell_theta);

/// §4.3.1: k starts at 1 and goes up; it stops at the smallest k ≤ kmax whose table reaches as many
/// neighbouring cells as any k ≤ kmax (with few reversals allowed the lateral cells stay out of reach and k
/// stays small; with more, k grows until the parallel moves appear).
SequenceTable chooseSequenceTable(const CarParams& car, const SequenceSpec& spec);

/// chooseSequenceTable, kept for later calls with the same car and spec: a table depends on nothing
/// else (the thesis builds it once, off line), so later plans do not pay for it again. Thread-safe;
/// the table returned is shared and must not be changed.
std::shared_ptr<const SequenceTable> sharedSequenceTable(const CarParams& car, const SequenceSpec& spec);

/// The k = 1 table: the six plain actions (the "simple-minded" controller of Fig. 4-38).
SequenceTable plainActionTable(const CarParams& car, double delta_t);

/// Poses after each action of sequence s driven from q without obstacles (q excluded).
std::vector<Pose2> sequencePoses(const SequenceTable& t, const ActionSequence& s, const Pose2& q);

} // namespace lcnp
