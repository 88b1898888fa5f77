#pragma once
// Local controllers keyed by context (§3.2.2, §4.2.5): a forward table per 6-bit neighbour pattern,
// built on demand from the simulator the first time the context is met (Fig. 4-28), cached and
// reused. Context 0 (all neighbours free) is the free-space controller, sampled with no obstacles.
#include "core/control/actions.h"
#include "core/control/simulator.h"
#include "core/control/table.h"
#include "core/cspace/grid.h"

#include <array>
#include <memory>
#include <vector>

namespace lcnp {

struct ControllerParams {
  ActionSetParams actions;
  InversionMetric metric = InversionMetric::Euclidean;
  size_t kd_threshold = 100;
  double min_motion = 1e-5;  // entries whose normalized Δ is smaller than this are dropped (no effect)
};

struct LocalController {
  int id = 0;                // order of construction, 0-based
  uint8_t context = 0;
  Pose2 built_at;            // the state the table was sampled from
  ForwardTable table;
  int sampled = 0;           // simulator calls made to build it
  double build_ms = 0;
};

class ControllerLibrary {
 public:
  /// `with_obstacles` simulates the scene; `free_space` the object alone (for context 0).
  ControllerLibrary(const Polygon& objectLocal, const ControllerParams& params, PushSimulator with_obstacles,
                    PushSimulator free_space);

  /// The controller of `context`, building it from state `at` when it does not exist yet.
  /// `built` tells whether this call built it.
  LocalController& get(uint8_t context, const Pose2& at, bool* built = nullptr);
  /// The controller of a context if it was built, else nullptr.
  LocalController* find(uint8_t context);
  const LocalController* find(uint8_t context) const;

  /// Samples every action from `at` through `sim` into a fresh table (no caching).
  LocalController build(uint8_t context, const Pose2& at, const PushSimulator& sim) const;

  const std::vector<PushPrimitive>& actions() const { return actions_; }
  const ControllerParams& params() const { return params_; }
  /// The pushed object's outline (object frame).
  const Polygon& object() const { return object_; }
  double dMax() const { return d_max_; }
  size_t builtCount() const { return order_.size(); }
  /// Contexts in the order their controllers were built.
  const std::vector<uint8_t>& builtOrder() const { return order_; }

 private:
  ControllerParams params_;
  Polygon object_;
  double d_max_;
  std::vector<PushPrimitive> actions_;
  PushSimulator with_obstacles_, free_space_;
  std::array<std::unique_ptr<LocalController>, 64> by_context_;
  std::vector<uint8_t> order_;
};

} // namespace lcnp
