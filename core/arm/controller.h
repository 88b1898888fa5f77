#pragma once
// The trajectory controller of §5.3.1: it runs at 35 Hz, accepts joint-space commands into a queue
// and, every tick, sends the joint setpoint of the current segment to the arm. The controller is
// ticked with a time, so tests drive it with a fake clock; ControllerThread ticks it in real time.
#include "core/arm/trajectory.h"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace lcnp {

constexpr double kPumaControllerHz = 35.0;  // thesis §5.3.1

/// One joint-space command: go to `target` by the given interpolation at `speed` × the rates.
struct JointCommand {
  Joints target = Joints::Zero();
  Interpolation interp = Interpolation::QLQ;
  double speed = 1.0;  // (0, 1]
};

/// What one tick produced.
struct ControllerState {
  double time = 0;        // the tick's time, s (the caller's clock)
  TrajectorySample setpoint;
  bool moving = false;    // a segment is active
  size_t queued = 0;      // segments waiting after the active one
  uint64_t ticks = 0;
};

class TrajectoryController {
 public:
  /// Starts at rest at `start`, which must lie within the model's joint limits.
  TrajectoryController(PumaModel model, const Joints& start, JointRates rates = pumaDefaultRates(),
                       double rate_hz = kPumaControllerHz);

  /// Queues the move from the last queued target to c.target. Returns the reason when refused
  /// (target outside the joint limits, not finite, speed outside (0, 1]); nothing is queued then.
  std::optional<std::string> enqueue(const JointCommand& c);
  /// Queues ready-made segments; the first must start at the last queued target (1e-9 rad).
  std::optional<std::string> enqueue(const JointTrajectory& tr);
  /// Drops the waiting segments; the active one runs to its end.
  void clearQueue();
  /// Holds the current setpoint now and drops everything queued (an emergency stop).
  void abort();

  /// Advances to `now` (seconds, monotone) and returns the setpoint to send.
  ControllerState tick(double now);

  ControllerState last() const;
  bool idle() const;
  /// Blocks until no segment is active or queued, or the timeout passes; true when idle.
  bool waitIdle(std::chrono::milliseconds timeout) const;
  /// Where the queue will leave the arm.
  Joints queuedTarget() const;
  double rateHz() const { return rate_hz_; }
  double period() const { return 1.0 / rate_hz_; }
  const PumaModel& model() const { return model_; }
  const JointRates& rates() const { return rates_; }

 private:
  PumaModel model_;
  JointRates rates_;
  double rate_hz_;
  mutable std::mutex mu_;
  mutable std::condition_variable idle_cv_;
  std::deque<JointSegment> queue_;
  std::optional<JointSegment> active_;
  double active_start_ = 0;
  Joints tail_;  // end of the last queued segment
  Joints hold_;  // setpoint when nothing is active
  ControllerState last_;
};

/// Timing of a real-time loop: periods between successive ticks.
struct TickStats {
  size_t ticks = 0;
  double mean_period = 0;  // s
  double stddev = 0;       // s
  double max_abs_error = 0;  // largest |period − nominal|, s
  double min_period = 0, max_period = 0;
};
TickStats tickStats(const std::vector<double>& tick_times, double nominal_period);

/// Ticks a controller at its rate on its own thread (absolute deadlines on steady_clock, so the
/// period does not drift) and hands every state to `sink` (the arm, a simulator, a log).
class ControllerThread {
 public:
  using Sink = std::function<void(const ControllerState&)>;
  explicit ControllerThread(TrajectoryController& c, Sink sink = {});
  ~ControllerThread();
  ControllerThread(const ControllerThread&) = delete;
  ControllerThread& operator=(const ControllerThread&) = delete;
  void start();
  void stop();
  bool running() const { return running_; }
  /// Timing of the ticks so far (keeps the last 100 000 tick times).
  TickStats stats() const;

 private:
  void loop();
  TrajectoryController& ctl_;
  Sink sink_;
  std::thread th_;
  std::atomic<bool> running_{false};
  mutable std::mutex mu_;
  std::vector<double> times_;
};

} // namespace lcnp
