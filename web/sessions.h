#pragma once
// The live sessions of the server: each its own lcnp::Session (so one never touches another's state),
// a cap on how many live at once, and an idle expiry. Thread-safe.
#include "core/session/session.h"

#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace lcnp::web {

struct SessionEntry {
  std::string id;
  std::unique_ptr<Session> session;
  std::chrono::steady_clock::time_point created;
  std::chrono::steady_clock::time_point last_used;  // guarded by the registry's mutex

  /// The state as GET .../state answers it without the scene (the Snapshot JSON plus
  /// "backend_status"), serialised once per snapshot and backend status: many clients polling or
  /// streaming one run then cost one serialisation per version, not one per request.
  std::string stateBody();

 private:
  std::mutex state_mu_;
  std::shared_ptr<const Snapshot> state_snap_;  // the snapshot state_body_ was made from (kept alive)
  std::string state_backend_, state_body_;
};

class SessionRegistry {
 public:
  SessionRegistry(size_t max_sessions, double idle_timeout_s);
  ~SessionRegistry();

  /// Adds a session (already loaded); returns its new id, or "" when the cap is reached.
  std::string add(std::unique_ptr<Session> s);
  /// The session and marks it used, or nullptr when unknown. The shared_ptr keeps it alive while a
  /// request uses it even if it is deleted meanwhile.
  std::shared_ptr<SessionEntry> get(const std::string& id);
  bool remove(const std::string& id);
  /// Drops sessions idle longer than the timeout (busy ones are kept). Returns how many.
  size_t expire();
  std::vector<std::shared_ptr<SessionEntry>> list();
  size_t size();
  size_t capacity() const { return max_; }
  double idleTimeout() const { return idle_s_; }

 private:
  std::string newId();
  size_t max_;
  double idle_s_;
  std::mutex mu_;
  std::map<std::string, std::shared_ptr<SessionEntry>> map_;
};

} // namespace lcnp::web
