#pragma once
// One way to stop a long operation (OMPL's PlannerTerminationCondition): the planner, the C-space
// build, the car planner, the path verifier and batch runs poll a CancelToken and stop when it says
// so, reporting "cancelled". A token is a flag shared by its copies, an optional deadline, or both;
// `a || b` stops when either does.
#include <atomic>
#include <chrono>
#include <memory>
#include <optional>
#include <stdexcept>
#include <vector>

namespace lcnp {

/// Thrown by an operation that was cancelled and has no partial result to return.
struct Cancelled : std::runtime_error {
  Cancelled() : std::runtime_error("cancelled") {}
};

class CancelToken {
 public:
  using Clock = std::chrono::steady_clock;

  /// Never cancels (the default of every option struct).
  CancelToken() = default;
  /// A token with its own flag, not set; copies share it.
  static CancelToken flag();
  /// Cancels once `t` has passed.
  static CancelToken deadline(Clock::time_point t);
  /// Cancels once `d` has passed from now.
  static CancelToken after(Clock::duration d) { return deadline(Clock::now() + d); }

  /// Sets every flag this token watches (no effect on a token with no flag).
  void cancel() const;
  /// Clears the flags again: the owner re-arms its token between operations.
  void reset() const;
  /// True once a watched flag is set or the deadline has passed. Cheap enough to poll in a loop.
  bool cancelled() const;
  /// Throws Cancelled when cancelled().
  void throwIfCancelled() const {
    if (cancelled()) throw Cancelled();
  }

  /// Cancels when either does: the flags of both, the earlier deadline.
  friend CancelToken operator||(const CancelToken& a, const CancelToken& b);

 private:
  std::vector<std::shared_ptr<std::atomic<bool>>> flags_;
  std::optional<Clock::time_point> deadline_;
};

} // namespace lcnp
