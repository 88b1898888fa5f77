#pragma once
// A forward table of one local controller (§3.2.4, §4.2.2): action → Δx = (δx, δy, δθ) in the object
// frame, inverted at run time by nearest neighbour of the desired differential motion and the
// min-norm rule (eq. 3.4) with the null action always available.
#include "core/geom/vec2.h"

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace lcnp {

/// How a desired motion is compared with a table entry. Both work in the normalized space
/// (δx, δy, d_max·δθ): Euclidean takes the 3-D euclidean norm, Split adds the translation norm and
/// the scaled rotation magnitude (rotation treated apart from translation).
enum class InversionMetric { Euclidean, Split };
const char* metricName(InversionMetric m);  // "euclidean", "split"
bool parseMetric(const std::string& s, InversionMetric& out);

struct TableEntry {
  int action = -1;      // index into the controller's action set
  Pose2 delta;          // object-frame motion the action produced when the table was built
  int uses = 0;         // times chosen at run time
  int successes = 0;    // times the chosen push brought the object nearer its target (§3.3.1)
};

/// Which entries selection may use: an entry tried at least `min_uses` times with a success ratio
/// below `min_success` is skipped (0 disables).
/// Among allowed entries that give the same differential motion — within `same_motion` (metric
/// units, normalized metres) of the nearest one's distance — the one with the best record wins
/// (§3.3.1, last paragraph): highest (successes + 1) / (uses + 2); the nearest keeps ties, so a
/// table without statistics selects exactly as before. Negative disables.
struct SelectionFilter {
  int min_uses = 0;            // 0: off
  double min_success = 0.2;
  double same_motion = 1e-4;
  /// Entries whose action the world cannot make now (optional; e.g. a pusher start inside a wall).
  std::function<bool(const TableEntry&)> feasible;
  bool allowed(const TableEntry& e) const {
    if (feasible && !feasible(e)) return false;
    return min_uses <= 0 || e.uses < min_uses || double(e.successes) >= min_success * e.uses;
  }
};

struct Selection {
  int entry = -1;         // -1: the null action (nothing makes progress)
  double cost = 0;        // ‖desired − Δ‖ of the chosen entry (or of the null action)
  double null_cost = 0;   // ‖desired‖: what doing nothing leaves
};

class ForwardTable {
 public:
  /// d_max scales rotation into length; tables with more than kd_threshold entries use a k-d tree.
  explicit ForwardTable(double d_max = 0.05, size_t kd_threshold = 100);
  ~ForwardTable();
  ForwardTable(ForwardTable&&) noexcept;
  ForwardTable& operator=(ForwardTable&&) noexcept;

  void add(int action, const Pose2& delta);
  /// Builds the search index (a k-d tree above the threshold). Called by select() when stale.
  void finalize();

  size_t size() const { return entries_.size(); }
  bool usesKdTree() const { return kd_ != nullptr; }
  double dMax() const { return d_max_; }
  const std::vector<TableEntry>& entries() const { return entries_; }

  /// Distance between two motions in the chosen metric.
  double distance(const Pose2& a, const Pose2& b, InversionMetric m) const;
  /// Nearest allowed entry to `desired` (-1 when none), through the index.
  int nearest(const Pose2& desired, InversionMetric m, const SelectionFilter& f = {});
  /// The same by a plain scan of every entry (the reference the index must agree with).
  int nearestLinear(const Pose2& desired, InversionMetric m, const SelectionFilter& f = {}) const;
  /// Min-norm selection (eq. 3.4): the entry whose Δ leaves the least of `desired`, or the null
  /// action when no entry improves on doing nothing by more than min_gain (a fraction of ‖desired‖).
  Selection select(const Pose2& desired, InversionMetric m, const SelectionFilter& f = {}, double min_gain = 1e-6);
  /// Per-entry statistics after a run-time use.
  void recordOutcome(int entry, bool success);

 private:
  struct KdIndex;
  std::array<double, 3> point(const Pose2& d) const { return {d.x, d.y, d_max_ * d.theta}; }
  // The best-record entry among `candidates` giving the same motion as `best` (see SelectionFilter).
  int preferProven(const Pose2& desired, InversionMetric m, const SelectionFilter& f, int best,
                   const std::vector<size_t>* candidates) const;
  double d_max_;
  size_t kd_threshold_;
  std::vector<TableEntry> entries_;
  std::unique_ptr<KdIndex> kd_;
  bool stale_ = true;
};

} // namespace lcnp
