#include "web/sessions.h"

#include "web/csprng.h"

namespace lcnp::web {

std::string SessionEntry::stateBody() {
  using nlohmann::json;
  std::shared_ptr<const Snapshot> snap = session->snapshot();
  json status = session->backendStatus();
  std::string status_text = status.dump(-1, ' ', false, json::error_handler_t::replace);
  std::lock_guard<std::mutex> l(state_mu_);
  if (snap != state_snap_ || status_text != state_backend_) {
    json j = toJson(*snap, false);
    j["backend_status"] = std::move(status);
    state_body_ = j.dump(-1, ' ', false, json::error_handler_t::replace);
    state_snap_ = std::move(snap);
    state_backend_ = std::move(status_text);
  }
  return state_body_;
}

SessionRegistry::SessionRegistry(size_t max_sessions, double idle_timeout_s)
    : max_(max_sessions), idle_s_(idle_timeout_s) {}

SessionRegistry::~SessionRegistry() {
  std::map<std::string, std::shared_ptr<SessionEntry>> dead;
  {
    std::lock_guard<std::mutex> l(mu_);
    dead.swap(map_);
  }
  for (auto& [id, e] : dead)
    if (e->session) e->session->cancel();
}

// Unguessable ids: a session id is a capability when several clients share a server, so it is 128
// bits from the kernel's CSPRNG (no counter, no seeded PRNG whose state a few ids would reveal).
std::string SessionRegistry::newId() { return randomHex(16); }

std::string SessionRegistry::add(std::unique_ptr<Session> s) {
  expire();
  auto e = std::make_shared<SessionEntry>();
  e->session = std::move(s);
  e->created = e->last_used = std::chrono::steady_clock::now();
  std::lock_guard<std::mutex> l(mu_);
  if (map_.size() >= max_) return "";
  do e->id = newId(); while (map_.count(e->id));
  map_[e->id] = e;
  return e->id;
}

std::shared_ptr<SessionEntry> SessionRegistry::get(const std::string& id) {
  std::lock_guard<std::mutex> l(mu_);
  auto it = map_.find(id);
  if (it == map_.end()) return nullptr;
  it->second->last_used = std::chrono::steady_clock::now();
  return it->second;
}

bool SessionRegistry::remove(const std::string& id) {
  std::shared_ptr<SessionEntry> e;
  {
    std::lock_guard<std::mutex> l(mu_);
    auto it = map_.find(id);
    if (it == map_.end()) return false;
    e = it->second;
    map_.erase(it);
  }
  e->session->cancel();  // the Session is destroyed (joined) when the last request lets go of it
  return true;
}

size_t SessionRegistry::expire() {
  std::vector<std::shared_ptr<SessionEntry>> dead;
  {
    std::lock_guard<std::mutex> l(mu_);
    const auto now = std::chrono::steady_clock::now();
    for (auto it = map_.begin(); it != map_.end();) {
      const double idle = std::chrono::duration<double>(now - it->second->last_used).count();
      if (idle > idle_s_ && !it->second->session->busy()) {
        dead.push_back(it->second);
        it = map_.erase(it);
      } else {
        ++it;
      }
    }
  }
  return dead.size();  // destroyed here, outside the lock
}

std::vector<std::shared_ptr<SessionEntry>> SessionRegistry::list() {
  std::lock_guard<std::mutex> l(mu_);
  std::vector<std::shared_ptr<SessionEntry>> v;
  for (auto& [id, e] : map_) v.push_back(e);
  return v;
}

size_t SessionRegistry::size() {
  std::lock_guard<std::mutex> l(mu_);
  return map_.size();
}

} // namespace lcnp::web
