#include "core/robot/rig_link.h"

#include "core/scene/json_read.h"
#include "core/util/error.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace lcnp {

using Clock = std::chrono::steady_clock;

namespace {
int64_t nowNs() { return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count(); }
int msLeft(Clock::time_point deadline) {
  auto d = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
  return d < 0 ? 0 : int(d);
}
} // namespace

std::pair<std::string, int> parseHostPort(const std::string& s, const std::string& what) {
  const size_t c = s.rfind(':');
  if (c == std::string::npos || c == 0 || c + 1 == s.size())
    throw InputError("", "", what + " expects HOST:PORT, got '" + s + "'");
  const std::string host = s.substr(0, c), p = s.substr(c + 1);
  int port = 0;
  for (char ch : p) {
    if (ch < '0' || ch > '9' || port > 65535) throw InputError("", "", what + ": bad port '" + p + "'");
    port = port * 10 + (ch - '0');
  }
  if (port < 1 || port > 65535) throw InputError("", "", what + ": port must be 1-65535, got '" + p + "'");
  return {host, port};
}

// ---------------------------------------------------------------------------------------------
// LineSocket

LineSocket::~LineSocket() { close(); }
LineSocket::LineSocket(LineSocket&& o) noexcept : fd_(o.fd_), buf_(std::move(o.buf_)) { o.fd_ = -1; }
LineSocket& LineSocket::operator=(LineSocket&& o) noexcept {
  if (this != &o) {
    close();
    fd_ = o.fd_;
    buf_ = std::move(o.buf_);
    o.fd_ = -1;
  }
  return *this;
}

bool LineSocket::sendLine(const std::string& line, int timeout_ms) {
  if (fd_ < 0) return false;
  std::string data = line;
  data += '\n';
  const auto deadline = Clock::now() + std::chrono::milliseconds(timeout_ms);
  size_t off = 0;
  while (off < data.size()) {
    ssize_t n = ::send(fd_, data.data() + off, data.size() - off, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n > 0) {
      off += size_t(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      int left = msLeft(deadline);
      if (left <= 0) return false;
      pollfd p{fd_, POLLOUT, 0};
      int r = ::poll(&p, 1, left);
      if (r < 0 && errno != EINTR) return false;
      if (r > 0 && (p.revents & (POLLERR | POLLHUP | POLLNVAL))) return false;
      continue;
    }
    return false;
  }
  return true;
}

ReadResult LineSocket::readLine(std::string& out, int timeout_ms) {
  if (fd_ < 0) return ReadResult::Closed;
  const auto deadline = Clock::now() + std::chrono::milliseconds(timeout_ms);
  for (;;) {
    size_t nl = buf_.find('\n');
    if (nl > kRigMaxLineBytes && buf_.size() > kRigMaxLineBytes) {  // over the limit, with or without its newline yet
      overlong_ = true;
      return ReadResult::Closed;
    }
    if (nl != std::string::npos) {
      out.assign(buf_, 0, nl);
      if (!out.empty() && out.back() == '\r') out.pop_back();
      buf_.erase(0, nl + 1);
      return ReadResult::Line;
    }
    pollfd p{fd_, POLLIN, 0};
    int r = ::poll(&p, 1, msLeft(deadline));
    if (r < 0) {
      if (errno == EINTR) continue;
      return ReadResult::Closed;
    }
    if (r == 0) return ReadResult::Timeout;
    char tmp[65536];
    ssize_t n = ::recv(fd_, tmp, sizeof tmp, MSG_DONTWAIT);
    if (n > 0) {
      buf_.append(tmp, size_t(n));
      continue;
    }
    if (n < 0 && (errno == EINTR || errno == EAGAIN || errno == EWOULDBLOCK)) continue;
    return ReadResult::Closed;  // 0: the peer closed; < 0: an error
  }
}

void LineSocket::shutdown() {
  if (fd_ >= 0) ::shutdown(fd_, SHUT_RDWR);
}

void LineSocket::finishWriting() {
  if (fd_ >= 0) ::shutdown(fd_, SHUT_WR);
}

void LineSocket::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  buf_.clear();
}

LineSocket connectTcp(const std::string& host, int port, int timeout_ms, std::string* error) {
  addrinfo hints{}, *res = nullptr;
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_STREAM;
  int rc = ::getaddrinfo(host.c_str(), std::to_string(port).c_str(), &hints, &res);
  if (rc != 0 || !res) {
    if (error) *error = "cannot resolve " + host + ": " + gai_strerror(rc);
    return {};
  }
  int fd = ::socket(res->ai_family, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    ::freeaddrinfo(res);
    if (error) *error = std::string("socket: ") + std::strerror(errno);
    return {};
  }
  ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK);
  rc = ::connect(fd, res->ai_addr, res->ai_addrlen);
  ::freeaddrinfo(res);
  const std::string where = host + ":" + std::to_string(port);
  if (rc < 0 && errno != EINPROGRESS) {
    if (error) *error = "cannot connect to " + where + ": " + std::strerror(errno);
    ::close(fd);
    return {};
  }
  if (rc < 0) {
    pollfd p{fd, POLLOUT, 0};
    int r;
    do r = ::poll(&p, 1, timeout_ms);
    while (r < 0 && errno == EINTR);
    int err = 0;
    socklen_t len = sizeof err;
    if (r > 0) ::getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &len);
    if (r <= 0 || err != 0) {
      if (error)
        *error = "cannot connect to " + where + ": " +
                 (r == 0 ? "no answer within " + std::to_string(timeout_ms) + " ms" : std::string(std::strerror(err ? err : errno)));
      ::close(fd);
      return {};
    }
  }
  int one = 1;
  ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  return LineSocket(fd);
}

// ---------------------------------------------------------------------------------------------
// TcpListener

TcpListener::TcpListener(const std::string& bind_address, int port) : bind_(bind_address) {
  if (port < 0 || port > 65535) throw std::runtime_error("port must be 0-65535");
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(uint16_t(port));
  if (::inet_pton(AF_INET, bind_address.c_str(), &a.sin_addr) != 1)
    throw std::runtime_error("bind address must be an IPv4 address, got '" + bind_address + "'");
  fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw std::runtime_error(std::string("socket: ") + std::strerror(errno));
  int one = 1;
  ::setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  if (::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) < 0 || ::listen(fd_, 4) < 0) {
    std::string why = std::strerror(errno);
    ::close(fd_);
    fd_ = -1;
    throw std::runtime_error("cannot listen on " + bind_address + ":" + std::to_string(port) + ": " + why);
  }
  socklen_t len = sizeof a;
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
  port_ = ntohs(a.sin_port);
}

TcpListener::~TcpListener() { close(); }

void TcpListener::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

LineSocket TcpListener::accept(int timeout_ms) {
  if (fd_ < 0) return {};
  pollfd p{fd_, POLLIN, 0};
  if (::poll(&p, 1, timeout_ms) <= 0) return {};
  int fd = ::accept4(fd_, nullptr, nullptr, SOCK_CLOEXEC);
  if (fd < 0) return {};
  int one = 1;
  ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  return LineSocket(fd);
}

// ---------------------------------------------------------------------------------------------
// RigLink

RigLink::RigLink(LineSocket s, RigLinkOptions opt, OnMessage on_message, OnClose on_close, MakeHeartbeat heartbeat)
    : sock_(std::move(s)), opt_(opt), on_message_(std::move(on_message)), on_close_(std::move(on_close)),
      heartbeat_(std::move(heartbeat)) {
  last_rx_ns_ = nowNs();
  if (!sock_.valid()) {
    open_ = false;
    close_called_ = true;
    return;
  }
  reader_ = std::thread([this] { readLoop(); });
  writer_ = std::thread([this] { writeLoop(); });
}

RigLink::~RigLink() {
  close("link closed");
  if (reader_.joinable()) reader_.join();
  if (writer_.joinable()) writer_.join();
  sock_.close();
}

void RigLink::send(const RigMessage& m) {
  if (!open_) return;
  std::string line = encodeRigLine(m);
  {
    std::lock_guard<std::mutex> l(mu_);
    out_.emplace_back(Clock::now() + std::chrono::milliseconds(opt_.send_delay_ms), std::move(line));
  }
  cv_.notify_all();
}

void RigLink::sendRawLine(std::string line) {
  if (!open_) return;
  {
    std::lock_guard<std::mutex> l(mu_);
    out_.emplace_back(Clock::now() + std::chrono::milliseconds(opt_.send_delay_ms), std::move(line));
  }
  cv_.notify_all();
}

void RigLink::close(const std::string& why) {
  // the callback first, so whoever sees the link closed also finds the reason
  if (!close_called_.exchange(true) && on_close_) on_close_(why);
  open_ = false;
  sock_.shutdown();
  cv_.notify_all();
  drained_.notify_all();
}

bool RigLink::flush(int timeout_ms) {
  std::unique_lock<std::mutex> l(mu_);
  return drained_.wait_for(l, std::chrono::milliseconds(timeout_ms), [&] { return !open_ || (out_.empty() && !sending_); });
}

double RigLink::msSinceReceive() const { return (nowNs() - last_rx_ns_.load()) / 1e6; }

void RigLink::readLoop() {
  std::string line;
  while (open_) {
    ReadResult r = sock_.readLine(line, 50);
    if (!open_) break;
    if (r == ReadResult::Closed) {
      close(sock_.overlong() ? "a line over " + std::to_string(kRigMaxLineBytes >> 20) + " MiB came (a protocol error)"
                             : "the peer closed the connection");
      break;
    }
    if (r == ReadResult::Timeout) {
      if (msSinceReceive() > opt_.timeout_ms)
        close("nothing heard for " + std::to_string(opt_.timeout_ms) + " ms (heartbeat timeout)");
      continue;
    }
    last_rx_ns_ = nowNs();
    if (line.empty()) continue;
    // Every bad line is a protocol error answered with its reason, never the end of the process:
    // a line that does not parse, and one the handler cannot act on (it threw), alike.
    RigMessage m;
    try {
      m = parseRigLine(line);
    } catch (const std::exception& e) {
      ++malformed_;
      send(RigError{e.what()});
      continue;
    }
    if (!on_message_) continue;
    try {
      on_message_(m);
    } catch (const std::exception& e) {
      ++malformed_;
      send(RigError{"cannot act on the " + rigMessageType(m) + " line: " + jsonread::printable(e.what())});
    }
  }
}

void RigLink::writeLoop() {
  auto next_hb = Clock::now();
  std::unique_lock<std::mutex> l(mu_);
  while (open_) {
    auto now = Clock::now();
    if (heartbeat_ && now >= next_hb) {
      l.unlock();  // the callback may take its owner's lock
      std::string hb = encodeRigLine(heartbeat_());
      l.lock();
      out_.emplace_back(now + std::chrono::milliseconds(opt_.send_delay_ms), std::move(hb));
      next_hb = now + std::chrono::milliseconds(opt_.heartbeat_ms);
    }
    if (!out_.empty() && out_.front().first <= now) {
      std::string line = std::move(out_.front().second);
      out_.pop_front();
      sending_ = true;
      l.unlock();
      bool ok = sock_.sendLine(line, opt_.send_timeout_ms);
      l.lock();
      sending_ = false;
      drained_.notify_all();
      if (!ok) {
        l.unlock();
        close("send failed (the peer is gone or not reading)");
        return;
      }
      continue;
    }
    auto wake = heartbeat_ ? next_hb : now + std::chrono::milliseconds(100);
    if (!out_.empty() && out_.front().first < wake) wake = out_.front().first;
    cv_.wait_until(l, wake);
  }
}

} // namespace lcnp
