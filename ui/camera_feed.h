#pragma once
// The camera panel's feed: Session::camera(detect) renders (or fetches) a frame and runs the
// recognizer, 10–20 ms, so it runs on a background std::async; the UI keeps the last result and asks
// for a new one when the snapshot changed, at most `max_hz` times a second.
#include "core/session/session.h"

#include <chrono>
#include <future>
#include <memory>

namespace lcnp::ui {

class CameraFeed {
 public:
  explicit CameraFeed(double max_hz = 5.0) : max_hz_(max_hz) {}
  ~CameraFeed();
  /// Once per frame while the panel is shown: collects a finished job, starts one when due.
  void poll(const Session& session, uint64_t snapshot_version);
  /// The latest view (null before the first one is ready).
  std::shared_ptr<const CameraView> latest() const { return latest_; }
  /// Increments with every new view (so the panel re-uploads its texture).
  uint64_t version() const { return version_; }
  /// The snapshot version the latest view was asked for.
  uint64_t viewOfSnapshot() const { return latest_of_; }
  bool busy() const { return job_.valid(); }
  /// Blocks until a view of at least this snapshot version is in (scripts); false on timeout.
  bool waitFor(const Session& session, uint64_t snapshot_version, double timeout_s);

 private:
  bool collect(bool wait);
  double max_hz_;
  std::future<CameraView> job_;
  uint64_t job_of_ = 0;
  std::shared_ptr<const CameraView> latest_;
  uint64_t latest_of_ = 0, version_ = 0;
  bool asked_ = false;
  std::chrono::steady_clock::time_point last_start_{};
};

} // namespace lcnp::ui
