#pragma once
// The transport of the rig protocol: TCP with one JSON message per line (POSIX sockets). A RigLink
// is one connected end: a reader thread (every read has a timeout; nothing heard for timeout_ms
// closes the link) and a writer thread (queued lines, an optional added delay, heartbeats every
// heartbeat_ms). Both the engine side and the virtual rig use it.
#include "core/robot/rig_protocol.h"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

namespace lcnp {

/// "HOST:PORT" → (host, port). Throws InputError naming `what` (e.g. "--rig") when malformed.
std::pair<std::string, int> parseHostPort(const std::string& s, const std::string& what = "address");

enum class ReadResult { Line, Timeout, Closed };

/// A connected stream socket read and written as lines.
class LineSocket {
 public:
  LineSocket() = default;
  explicit LineSocket(int fd) : fd_(fd) {}
  ~LineSocket();
  LineSocket(LineSocket&& o) noexcept;
  LineSocket& operator=(LineSocket&& o) noexcept;
  LineSocket(const LineSocket&) = delete;
  LineSocket& operator=(const LineSocket&) = delete;

  bool valid() const { return fd_ >= 0; }
  /// Writes `line` and a newline; false when the peer is gone or it does not finish in timeout_ms.
  bool sendLine(const std::string& line, int timeout_ms);
  /// Reads one line (without the newline) waiting at most timeout_ms. A line longer than
  /// kRigMaxLineBytes closes the socket (Closed).
  ReadResult readLine(std::string& out, int timeout_ms);
  /// Wakes blocked readers and writers (shutdown); the descriptor stays until close().
  void shutdown();
  /// Ends our side of the stream (SHUT_WR): the peer reads what was sent, then end-of-file.
  void finishWriting();
  void close();
  /// The last Closed was a line over kRigMaxLineBytes, not the peer.
  bool overlong() const { return overlong_; }

 private:
  int fd_ = -1;
  std::string buf_;
  bool overlong_ = false;
};

/// Connects within timeout_ms; on failure returns an invalid socket and sets *error.
LineSocket connectTcp(const std::string& host, int port, int timeout_ms, std::string* error);

/// A listening socket. Throws std::runtime_error with the reason when it cannot bind.
class TcpListener {
 public:
  TcpListener(const std::string& bind_address, int port);
  ~TcpListener();
  TcpListener(const TcpListener&) = delete;
  TcpListener& operator=(const TcpListener&) = delete;
  int port() const { return port_; }
  std::string address() const { return bind_ + ":" + std::to_string(port_); }
  /// The next connection, or an invalid socket after timeout_ms.
  LineSocket accept(int timeout_ms);
  void close();

 private:
  int fd_ = -1;
  int port_ = 0;
  std::string bind_;
};

struct RigLinkOptions {
  int heartbeat_ms = kRigHeartbeatMs;
  int timeout_ms = kRigLinkTimeoutMs;
  int send_timeout_ms = 2000;
  int send_delay_ms = 0;  // every line (heartbeats too) leaves this much later (fault injection)
};

/// One end of a connection. Callbacks run on the link's reader thread; they must not destroy the link.
class RigLink {
 public:
  using OnMessage = std::function<void(const RigMessage&)>;
  using OnClose = std::function<void(const std::string& why)>;
  using MakeHeartbeat = std::function<RigMessage()>;
  RigLink(LineSocket s, RigLinkOptions opt, OnMessage on_message, OnClose on_close, MakeHeartbeat heartbeat = {});
  ~RigLink();
  RigLink(const RigLink&) = delete;
  RigLink& operator=(const RigLink&) = delete;

  /// Queues a message (dropped when the link is closed).
  void send(const RigMessage& m);
  /// Queues a line as it is, unchecked (fault injection: garbage and oversized lines).
  void sendRawLine(std::string line);
  /// Closes the link now: the close callback runs once, with `why`, then open() turns false (so
  /// whoever sees it closed can find the reason).
  void close(const std::string& why);
  /// Waits until every queued message has been written (or the link closed, or timeout_ms passed);
  /// false on the timeout.
  bool flush(int timeout_ms);
  bool open() const { return open_; }
  /// Wall milliseconds since the last line arrived.
  double msSinceReceive() const;
  int64_t malformedLines() const { return malformed_; }

 private:
  void readLoop();
  void writeLoop();
  LineSocket sock_;
  RigLinkOptions opt_;
  OnMessage on_message_;
  OnClose on_close_;
  MakeHeartbeat heartbeat_;
  std::atomic<bool> open_{true};
  std::atomic<bool> close_called_{false};
  std::atomic<int64_t> last_rx_ns_{0};
  std::atomic<int64_t> malformed_{0};
  std::mutex mu_;
  std::condition_variable cv_, drained_;
  bool sending_ = false;  // a line is being written (taken off out_, not yet on the socket)
  std::deque<std::pair<std::chrono::steady_clock::time_point, std::string>> out_;
  std::thread reader_, writer_;
};

} // namespace lcnp
