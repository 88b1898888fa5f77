#pragma once
// Batch runs over the task library (issue #5, "Batch runs"): every (scene/task, seed, method)
// combination, spread over threads, one row of figures per run, a summary and plots.
//
// Determinism: combinations are grouped into units of one (scene, task, method) with its seeds in
// increasing order. A unit starts from an empty controller library and keeps what it learns for
// its later seeds (the thesis's reuse, Fig. 4-32), so a row depends only on its task, method, seed
// and the parameters — not on the thread, the process or the MPI rank that ran it.
#include "core/session/session.h"
#include "core/util/cancel.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <functional>
#include <string>
#include <vector>

namespace lcnp {

/// The methods compared (issue #15: the thesis's baselines as the thesis ran them):
///   lcnp             LCNP under the profile's rules
///   free_space       the single free-space table, no context switching, no gray cells, no limit-cycle
///                    replanning, no refused-push filter; a segment that fails (MaxTries, stuck) ends the
///                    run, limit cycles and idle pushes (chatter) are counted, not repaired
///   lcnp_no_replan   LCNP's context controllers along the first nominal path only: a failed segment ends
///                    the run
inline const char* const kMethodLcnp = "lcnp";
inline const char* const kMethodFreeSpace = "free_space";
inline const char* const kMethodLcnpNoReplan = "lcnp_no_replan";
/// The geometric rule of §4.2.2 (Fig. 4-11) instead of any table, run like free_space.
inline const char* const kMethodGeometric = "geometric";
/// §4.2.2's first approach, hand-coded behaviours (core/control/behaviours.h: follow-path,
/// return-to-path, slide-along-contact with inhibition) instead of any table, run like free_space.
inline const char* const kMethodBehaviours = "behaviours";
/// Every method, in the order above.
const std::vector<std::string>& batchMethods();
/// The parameters a method sets on top of the profile's (and the spec's) values.
nlohmann::json methodParams(const std::string& method);

struct BatchSpec {
  std::string tasks = "*";   // glob on "scene/task" or the task id
  std::string shapes = "*";  // glob on the object's library shape id
  int seeds = 5;             // seeds 1..seeds
  std::vector<std::string> methods = {kMethodLcnp, kMethodFreeSpace};
  std::vector<std::string> scenes;  // library names or paths; empty = every library environment
  std::string profile = "default";                   // the parameter profile every run starts from
  nlohmann::json params = nlohmann::json::object();  // Session parameters applied on top of the profile
};

struct BatchCombo {
  int index = 0;  // position in the canonical order (scene, task, method, seed)
  std::string scene, task, object, shape, method;
  std::string label;  // the task's label (docs/scene-format.md), empty when it has none
  int seed = 1;
};

struct BatchRow {
  BatchCombo combo;
  bool success = false;
  int pushes = 0;
  double pusher_distance = 0;  // metres
  int contexts = 0;            // distinct contexts met
  int controllers_built = 0;   // during this run
  int replans = 0;
  int stuck = 0;               // segments ended because no action made progress (§4.2.5 failure 1)
  int limit_cycles = 0;        // limit cycles detected, replanned or only counted (§4.2.5 failure 2)
  int idle_pushes = 0;         // chatter: pushes that did not move the object (§4.2.5 failure 1)
  double position_error = 0;   // metres, true pose vs goal
  double theta_error = 0;      // radians
  double wall_ms = 0;
  std::string failure;
};

/// Every combination in canonical order. Throws InputError when a glob matches no task, a scene
/// cannot be read, seeds is out of range or a method is unknown.
std::vector<BatchCombo> enumerateCombos(const BatchSpec& spec);
/// Groups the combinations into units (same scene, task, method), seeds ascending; units in order.
std::vector<std::vector<BatchCombo>> batchUnits(const std::vector<BatchCombo>& combos);

struct BatchRunOptions {
  int jobs = 0;                            // threads; 0 = hardware concurrency
  CancelToken cancel;  // when it fires no new run starts; running ones finish (their rows are kept)
  /// Called (serialized) with every finished row, in completion order.
  std::function<void(const BatchRow&)> on_row;
};

struct BatchResult {
  std::vector<BatchRow> rows;  // sorted by index
  bool cancelled = false;      // opt.cancel fired and some planned runs were not made
};

/// Runs the units on `jobs` threads, each with its own Sessions.
BatchResult runUnits(const std::vector<std::vector<BatchCombo>>& units, const BatchSpec& spec,
                               const BatchRunOptions& opt = {});
/// One combination on a Session that has its scene loaded: `base` ({name: value}, the profile's and
/// the spec's parameters) with the method's parameters and the seed on top.
BatchRow runCombo(Session& s, const BatchCombo& c, const nlohmann::json& base);
/// The figures of a finished run.
BatchRow rowOf(const BatchCombo& c, const RunMetrics& m);

// ---- results.csv ----
std::string csvHeader();
std::string csvLine(const BatchRow& r);  // no trailing newline
/// Parses one data line written by csvLine; InputError on a malformed line.
BatchRow parseCsvLine(const std::string& line);
/// Reads a results.csv (header checked); InputError on a malformed file.
std::vector<BatchRow> readResultsCsv(const std::string& path);

// ---- summary ----
struct Stat {
  double mean = 0, median = 0;
};
Stat statOf(std::vector<double> v);
/// {"methods": {m: figures}, "tasks": {"scene/task": {m: figures}}, "scenes": {...}, "labels": {label:
/// {m: figures}} (unlabelled tasks under "(none)"), "runs": n}; the
/// figures are runs, successes, success_rate {mean, median over tasks}, and mean/median of pushes,
/// pusher_distance_m, contexts, controllers_built, replans, wall_ms, plus stuck and limit_cycle totals.
nlohmann::json summarizeRows(const std::vector<BatchRow>& rows);

/// Writes DIR/results.csv (sorted), DIR/summary.json (with `extra` merged in) and the plots
/// DIR/success.{png,svg}, DIR/pushes.{png,svg}, DIR/distance.{png,svg} (per scene) and
/// DIR/success_by_label.{png,svg}, DIR/pushes_by_label.{png,svg} (per task label). Returns the files written.
std::vector<std::string> writeBatchReport(const std::string& dir, std::vector<BatchRow> rows,
                                          const nlohmann::json& extra = nlohmann::json::object());

/// Progress on a stream: a redrawn bar (done/total, rate, ETA) on a terminal, else a line every 5 %.
class ProgressBar {
 public:
  ProgressBar(int total, std::FILE* out, bool tty);
  void update(int done);
  void finish();

 private:
  int total_, last_pct_ = -1;
  std::FILE* out_;
  bool tty_;
  double t0_;
};

} // namespace lcnp
