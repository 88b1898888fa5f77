#pragma once
// The engine's end of the rig protocol: connects, exchanges hellos, keeps the rig's latest status,
// and lets a caller wait (bounded) for one reply while heartbeats flow. Thread-safe.
#include "core/robot/rig_link.h"

#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace lcnp {

class RigClient {
 public:
  RigClient(std::string host, int port, RigLinkOptions opt = {});
  ~RigClient();
  RigClient(const RigClient&) = delete;
  RigClient& operator=(const RigClient&) = delete;

  /// (Re)connects and exchanges hellos within timeout_ms. nullopt on success, else why not.
  std::optional<std::string> connect(int timeout_ms);
  void disconnect(const std::string& why);
  bool up() const;
  /// "up", "down" or "connecting".
  std::string linkState() const;
  /// Why the link went down last ("" while up).
  std::string downReason() const;
  std::string address() const { return host_ + ":" + std::to_string(port_); }
  /// The rig's hello (rate, time scale) of the current connection.
  RigHello rigHello() const;
  std::optional<RigStatus> lastStatus() const;
  /// Wall milliseconds since anything arrived from the rig (a large number before any).
  double heartbeatAgeMs() const;
  /// Queues a message; false when the link is down.
  bool send(const RigMessage& m);

  enum class Wait { Got, Timeout, LinkDown, Interrupted };
  /// Waits up to timeout_ms for the first received message matching `pred` (it is taken out of
  /// the inbox). Returns early when the link drops or interrupt() is called.
  Wait waitFor(const std::function<bool(const RigMessage&)>& pred, int timeout_ms, RigMessage* out);
  /// Wakes every waiter with Interrupted (used by an e-stop); sticky until clearInterrupt().
  void interrupt();
  void clearInterrupt();
  /// Faults the rig reported since the last call.
  std::vector<RigFault> takeFaults();

 private:
  void onMessage(const RigMessage& m);
  void onClose(const std::string& why);

  std::string host_;
  int port_;
  RigLinkOptions opt_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::unique_ptr<RigLink> link_;
  bool connecting_ = false, up_ = false, interrupted_ = false;
  std::string down_reason_ = "not connected";
  std::optional<RigHello> hello_;
  std::optional<RigStatus> status_;
  std::deque<RigMessage> inbox_;
  std::vector<RigFault> faults_;
  std::atomic<uint64_t> hb_seq_{0};
};

} // namespace lcnp
