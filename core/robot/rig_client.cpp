#include "core/robot/rig_client.h"

#include <chrono>

namespace lcnp {

using Clock = std::chrono::steady_clock;

RigClient::RigClient(std::string host, int port, RigLinkOptions opt) : host_(std::move(host)), port_(port), opt_(opt) {}

RigClient::~RigClient() {
  std::unique_ptr<RigLink> l;
  {
    std::lock_guard<std::mutex> g(mu_);
    l = std::move(link_);
  }
  l.reset();  // joins its threads outside the lock (its close callback takes the lock)
}

std::optional<std::string> RigClient::connect(int timeout_ms) {
  std::unique_ptr<RigLink> old;
  {
    std::lock_guard<std::mutex> g(mu_);
    old = std::move(link_);
    connecting_ = true;
    up_ = false;
    hello_.reset();
    status_.reset();
    inbox_.clear();
  }
  old.reset();
  std::string err;
  LineSocket s = connectTcp(host_, port_, timeout_ms, &err);
  if (!s.valid()) {
    std::lock_guard<std::mutex> g(mu_);
    connecting_ = false;
    down_reason_ = err;
    return err;
  }
  auto link = std::make_unique<RigLink>(
      std::move(s), opt_, [this](const RigMessage& m) { onMessage(m); }, [this](const std::string& why) { onClose(why); },
      [this]() -> RigMessage {
        return RigHeartbeat{hb_seq_++, std::chrono::duration<double>(Clock::now().time_since_epoch()).count()};
      });
  RigHello mine;
  mine.name = "lcnp";
  mine.role = "client";
  link->send(mine);
  std::unique_lock<std::mutex> g(mu_);
  link_ = std::move(link);
  down_reason_.clear();
  const bool got = cv_.wait_for(g, std::chrono::milliseconds(timeout_ms), [&] { return hello_.has_value() || !link_->open(); });
  connecting_ = false;
  if (!got || !hello_) {
    std::string why = !got ? "no hello from the rig at " + address() + " within " + std::to_string(timeout_ms) + " ms"
                           : "the rig at " + address() + " closed the link: " + down_reason_;
    for (const RigMessage& m : inbox_)
      if (auto e = std::get_if<RigError>(&m)) why += " (the rig said: " + e->reason + ")";
    down_reason_ = why;
    std::unique_ptr<RigLink> l = std::move(link_);
    g.unlock();
    l.reset();
    return why;
  }
  if (hello_->protocol != kRigProtocolVersion) {
    std::string why = "the rig speaks protocol " + std::to_string(hello_->protocol) + ", this client " +
                      std::to_string(kRigProtocolVersion);
    down_reason_ = why;
    std::unique_ptr<RigLink> l = std::move(link_);
    g.unlock();
    l.reset();
    return why;
  }
  up_ = true;
  return std::nullopt;
}

void RigClient::disconnect(const std::string& why) {
  std::unique_ptr<RigLink> l;
  {
    std::lock_guard<std::mutex> g(mu_);
    l = std::move(link_);
    up_ = false;
    down_reason_ = why;
  }
  l.reset();
  cv_.notify_all();
}

bool RigClient::up() const {
  std::lock_guard<std::mutex> g(mu_);
  return up_ && link_ && link_->open();
}

std::string RigClient::linkState() const {
  std::lock_guard<std::mutex> g(mu_);
  if (connecting_) return "connecting";
  return up_ && link_ && link_->open() ? "up" : "down";
}

std::string RigClient::downReason() const {
  std::lock_guard<std::mutex> g(mu_);
  return down_reason_;
}

RigHello RigClient::rigHello() const {
  std::lock_guard<std::mutex> g(mu_);
  return hello_.value_or(RigHello{});
}

std::optional<RigStatus> RigClient::lastStatus() const {
  std::lock_guard<std::mutex> g(mu_);
  return status_;
}

double RigClient::heartbeatAgeMs() const {
  std::lock_guard<std::mutex> g(mu_);
  return link_ ? link_->msSinceReceive() : 1e9;
}

bool RigClient::send(const RigMessage& m) {
  std::lock_guard<std::mutex> g(mu_);
  if (!up_ || !link_ || !link_->open()) return false;
  link_->send(m);
  return true;
}

RigClient::Wait RigClient::waitFor(const std::function<bool(const RigMessage&)>& pred, int timeout_ms, RigMessage* out) {
  std::unique_lock<std::mutex> g(mu_);
  const auto deadline = Clock::now() + std::chrono::milliseconds(timeout_ms);
  for (;;) {
    for (auto it = inbox_.begin(); it != inbox_.end(); ++it) {
      if (pred(*it)) {
        if (out) *out = std::move(*it);
        inbox_.erase(it);
        return Wait::Got;
      }
    }
    if (interrupted_) return Wait::Interrupted;
    if (!up_ || !link_ || !link_->open()) return Wait::LinkDown;
    if (cv_.wait_until(g, deadline) == std::cv_status::timeout) {
      for (auto it = inbox_.begin(); it != inbox_.end(); ++it)
        if (pred(*it)) {
          if (out) *out = std::move(*it);
          inbox_.erase(it);
          return Wait::Got;
        }
      return Wait::Timeout;
    }
  }
}

void RigClient::interrupt() {
  {
    std::lock_guard<std::mutex> g(mu_);
    interrupted_ = true;
  }
  cv_.notify_all();
}

void RigClient::clearInterrupt() {
  std::lock_guard<std::mutex> g(mu_);
  interrupted_ = false;
}

std::vector<RigFault> RigClient::takeFaults() {
  std::lock_guard<std::mutex> g(mu_);
  std::vector<RigFault> f;
  f.swap(faults_);
  return f;
}

void RigClient::onMessage(const RigMessage& m) {
  {
    std::lock_guard<std::mutex> g(mu_);
    if (auto h = std::get_if<RigHello>(&m)) {
      hello_ = *h;
    } else if (std::holds_alternative<RigHeartbeat>(m)) {
      return;  // the link already noted the time
    } else if (auto s = std::get_if<RigStatus>(&m)) {
      status_ = *s;
    } else {
      if (auto f = std::get_if<RigFault>(&m)) faults_.push_back(*f);
      inbox_.push_back(m);
      while (inbox_.size() > 64) inbox_.pop_front();
    }
  }
  cv_.notify_all();
}

void RigClient::onClose(const std::string& why) {
  {
    std::lock_guard<std::mutex> g(mu_);
    up_ = false;
    down_reason_ = why;
  }
  cv_.notify_all();
}

} // namespace lcnp
