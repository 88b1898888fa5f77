#pragma once
// Ambiguous contexts (§1.2.4) and knowledge sets (eq. 6.7).
//   Ambiguity: the true state may lie anywhere in a region about the estimate (the sensing error
//   ball, or the knowledge set); when the free cells meeting that region have different contexts,
//   several controllers could apply. The thesis "chooses one randomly from this set"; the engine's
//   own rule takes the context of the estimate's nearest free cell. Both count the ambiguity.
//   Knowledge set: K_{t+1} = ForwardProject(u, f, K_t) ∩ SensorInterpretation(z(t)), kept as a box in
//   (x, y, θ): the box moved by the commanded push's predicted motion and grown by its uncertainty,
//   cut with the box about the reading that the sensing errors allow. Its centre is the estimate.
#include "core/cspace/grid.h"
#include "core/scene/scene.h"

#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace lcnp {

/// How the engine picks a context when the region about the estimate meets several.
enum class ContextChoice { Nearest, Random };
const char* contextChoiceName(ContextChoice c);  // "nearest", "random"
bool parseContextChoice(const std::string& s, ContextChoice& out);

/// The estimate the engine acts on: the reading itself, or the centre of the knowledge set.
enum class Estimator { Plain, KnowledgeSet };
const char* estimatorName(Estimator e);  // "plain", "knowledge"
bool parseEstimator(const std::string& s, Estimator& out);

/// Where the true state may be: x–y within a disc of radius hx (disc) or the box ±hx, ±hy about the
/// centre, θ within ±htheta.
struct StateRegion {
  Pose2 centre;
  double hx = 0, hy = 0, htheta = 0;
  bool disc = true;
};

/// The distinct contexts of the free cells meeting a region, in order of first meeting (cells
/// scanned by slice, row, column), with one such cell per context.
struct PossibleContexts {
  std::vector<uint8_t> contexts;
  std::vector<Cell> cells;  // cells[i] has context contexts[i]
  bool ambiguous() const { return contexts.size() > 1; }
};
PossibleContexts possibleContexts(const OccupancyGrid& grid, const StateRegion& region);

/// The thesis's choice: one of the possible contexts, uniformly.
size_t pickUniform(size_t n, std::mt19937_64& rng);

/// A bounded knowledge set (eq. 6.7) as an (x, y, θ) box.
class KnowledgeSet {
 public:
  /// The sensor interpretation of a reading: the box about z that the sensing errors allow.
  static StateRegion interpretation(const Pose2& z, const ErrorModel& err);
  /// K = SensorInterpretation(z): the start, and what a contradiction falls back to.
  void reset(const Pose2& z, const ErrorModel& err);
  /// ForwardProject: the box moved by the predicted table-frame motion and grown by `slack` times its
  /// size plus the push-direction error's sideways effect.
  void project(const Pose2& predicted_motion, const ErrorModel& err, double slack);
  /// K ∩ SensorInterpretation(z); an empty intersection (the models were wrong) resets K to the
  /// reading's box and returns false.
  bool update(const Pose2& z, const ErrorModel& err);
  const StateRegion& region() const { return k_; }
  Pose2 estimate() const { return k_.centre; }
  bool valid() const { return valid_; }
  int resets() const { return resets_; }

 private:
  StateRegion k_;
  bool valid_ = false;
  int resets_ = 0;
};

} // namespace lcnp
