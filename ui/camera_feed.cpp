#include "ui/camera_feed.h"

#include <thread>

namespace lcnp::ui {

CameraFeed::~CameraFeed() {
  if (job_.valid()) job_.wait();
}

bool CameraFeed::collect(bool wait) {
  if (!job_.valid()) return false;
  if (!wait && job_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return false;
  CameraView v;
  try {
    v = job_.get();
  } catch (const std::exception& e) {
    v.message = std::string("camera: ") + e.what();
  }
  latest_ = std::make_shared<const CameraView>(std::move(v));
  latest_of_ = job_of_;
  ++version_;
  return true;
}

void CameraFeed::poll(const Session& session, uint64_t snapshot_version) {
  collect(false);
  if (job_.valid()) return;
  const auto now = std::chrono::steady_clock::now();
  const bool stale = !asked_ || snapshot_version != latest_of_;
  if (!stale || now - last_start_ < std::chrono::duration<double>(1.0 / max_hz_)) return;
  asked_ = true;
  last_start_ = now;
  job_of_ = snapshot_version;
  const Session* s = &session;  // the Session outlives the feed (the studio owns both, feed last)
  job_ = std::async(std::launch::async, [s] { return s->camera(true); });
}

bool CameraFeed::waitFor(const Session& session, uint64_t snapshot_version, double timeout_s) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < until) {
    if (latest_ && latest_of_ >= snapshot_version) return true;
    if (job_.valid()) {
      collect(true);
      continue;
    }
    last_start_ = {};
    asked_ = false;
    poll(session, snapshot_version);
  }
  return latest_ && latest_of_ >= snapshot_version;
}

} // namespace lcnp::ui
