// The per-session WebSocket: the state on connect and on change, ≥ 30 Hz while a run goes, the same
// JSON commands as POST /command, refusal without the token or for an unknown session, and a client
// that stops reading: it delays no one else's stream nor the server's stop, and is closed.
#include "tests/web/http_client.h"
#include "web/server.h"

#include <civetweb.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

struct Inbox {
  std::mutex mu;
  std::condition_variable cv;
  std::vector<std::pair<Clock::time_point, json>> msgs;
  bool closed = false;

  // Waits (bounded) for a message after index `from` that satisfies pred; returns its index or -1.
  template <class P> int waitFor(size_t from, P pred, double timeout_s = 5) {
    std::unique_lock<std::mutex> l(mu);
    const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
    while (true) {
      for (size_t i = from; i < msgs.size(); ++i)
        if (pred(msgs[i].second)) return int(i);
      if (cv.wait_until(l, deadline) == std::cv_status::timeout) return -1;
    }
  }
};

int onData(mg_connection*, int bits, char* data, size_t len, void* user) {
  auto* in = static_cast<Inbox*>(user);
  if ((bits & 0xf) != MG_WEBSOCKET_OPCODE_TEXT) return 1;
  json j = json::parse(std::string(data, len), nullptr, false);
  std::lock_guard<std::mutex> l(in->mu);
  in->msgs.emplace_back(Clock::now(), j);
  in->cv.notify_all();
  return 1;
}

void onClose(const mg_connection*, void* user) {
  auto* in = static_cast<Inbox*>(user);
  std::lock_guard<std::mutex> l(in->mu);
  in->closed = true;
  in->cv.notify_all();
}

mg_connection* connectWs(int port, const std::string& path, Inbox* in) {
  char err[256] = "";
  return mg_connect_websocket_client("127.0.0.1", port, 0, err, sizeof err, path.c_str(), nullptr, onData, onClose, in);
}

void sendWs(mg_connection* c, const json& j) {
  const std::string s = j.dump();
  mg_websocket_client_write(c, MG_WEBSOCKET_OPCODE_TEXT, s.data(), s.size());
}

std::string createSession(int port, const std::map<std::string, std::string>& headers = {}) {
  webtest::HttpClient h(port);
  // sim_step small so the run lasts long enough to measure the stream rate
  auto r = h.request("POST", "/api/sessions",
                     json{{"scene_id", "peg-in-hole"},
                          {"params", {{"grid_nx", 64}, {"grid_ny", 64}, {"grid_nt", 36}, {"sim_step", 0.00005}}}}
                         .dump(),
                     headers);
  EXPECT_EQ(r.status, 201) << r.body;
  return r.status == 201 ? json::parse(r.body)["id"].get<std::string>() : "";
}

} // namespace

TEST(WebSocket, StateOnConnectCommandsAndStreamWhileRunning) {
  lcnp::web::ServerOptions o;
  o.port = 0;
  lcnp::web::Server server(o);
  server.start();
  const std::string id = createSession(server.port());
  Inbox in;
  mg_connection* c = connectWs(server.port(), "/api/sessions/" + id + "/ws", &in);
  ASSERT_NE(c, nullptr);
  auto isState = [](const json& m) { return m.value("type", "") == "state"; };
  ASSERT_GE(in.waitFor(0, isState), 0) << "no state on connect";

  sendWs(c, {{"cmd", "plan"}});
  const int r = in.waitFor(0, [](const json& m) { return m.value("type", "") == "result"; });
  ASSERT_GE(r, 0);
  {
    std::lock_guard<std::mutex> l(in.mu);
    EXPECT_TRUE(in.msgs[r].second["result"]["found"].get<bool>());
  }
  sendWs(c, json::parse(R"({"cmd": "set_param", "name": "k", "value": 0})"));
  EXPECT_GE(in.waitFor(0, [](const json& m) { return m.value("type", "") == "error" && m["status"] == 400; }), 0);
  const std::string broken = "{not json";
  mg_websocket_client_write(c, MG_WEBSOCKET_OPCODE_TEXT, broken.data(), broken.size());
  EXPECT_GE(in.waitFor(0, [](const json& m) {
    return m.value("type", "") == "error" && m.value("error", "").find("malformed JSON") != std::string::npos;
  }), 0);

  size_t before;
  {
    std::lock_guard<std::mutex> l(in.mu);
    before = in.msgs.size();
  }
  sendWs(c, {{"cmd", "run"}, {"async", true}});
  auto done = [](const json& m) {
    if (m.value("type", "") != "state") return false;
    const std::string s = m["state"]["status"];
    return s == "succeeded" || s == "failed";
  };
  ASSERT_GE(in.waitFor(before, done, 30), 0) << "the run did not finish in 30 s";
  {
    std::lock_guard<std::mutex> l(in.mu);
    std::vector<Clock::time_point> running;
    for (size_t i = before; i < in.msgs.size(); ++i)
      if (in.msgs[i].second.value("type", "") == "state" && in.msgs[i].second["state"]["status"] == "running")
        running.push_back(in.msgs[i].first);
    ASSERT_GE(running.size(), 1u);
    // Paced at 32 Hz while running: the typical (median) gap between state messages is ≤ 1/30 s plus
    // scheduling slack. Runs too short for three messages are reported, not judged.
    std::vector<double> gaps;
    for (size_t i = 1; i < running.size(); ++i) gaps.push_back(std::chrono::duration<double>(running[i] - running[i - 1]).count());
    if (gaps.size() >= 2) {
      std::sort(gaps.begin(), gaps.end());
      const double median = gaps[gaps.size() / 2];
      std::printf("[ ws ] %zu state messages while running, median gap %.1f ms (%.0f Hz)\n", running.size(), 1e3 * median,
                  1 / median);
      EXPECT_LE(median, 1.0 / 30 + 0.012);
    } else {
      std::printf("[ ws ] run too short (%zu running messages) to measure the stream rate\n", running.size());
    }
  }
  mg_close_connection(c);
  // bounded wait for the server to forget the client
  for (int i = 0; i < 100 && server.webSocketClients() > 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_EQ(server.webSocketClients(), 0u);
}

TEST(WebSocket, RefusedWithoutTokenOrForUnknownSession) {
  lcnp::web::ServerOptions o;
  o.port = 0;
  o.token = "tok";
  lcnp::web::Server server(o);
  server.start();
  const std::string id = createSession(server.port(), {{"Authorization", "Bearer tok"}});
  Inbox a, b, c;
  mg_connection* no_token = connectWs(server.port(), "/api/sessions/" + id + "/ws", &a);
  EXPECT_EQ(no_token, nullptr);
  if (no_token) mg_close_connection(no_token);
  mg_connection* unknown = connectWs(server.port(), "/api/sessions/nope/ws?token=tok", &b);
  EXPECT_EQ(unknown, nullptr);
  if (unknown) mg_close_connection(unknown);
  mg_connection* ok = connectWs(server.port(), "/api/sessions/" + id + "/ws?token=tok", &c);
  ASSERT_NE(ok, nullptr);
  EXPECT_GE(c.waitFor(0, [](const json& m) { return m.value("type", "") == "state"; }), 0);
  mg_close_connection(ok);
}

namespace {

// A raw WebSocket client with a 4 KB receive window that completes the upgrade (token in the query)
// and then never reads: the server's frames pile up in the socket buffers until its writes block.
// Returns the socket, or -1 when the upgrade did not answer 101.
int stalledClient(int port, const std::string& target) {
  const int fd = webtest::connectLoopback(port, 5, 4096);
  if (fd < 0) return -1;
  const std::string req = "GET " + target + " HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) +
                          "\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
                          "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n\r\n";
  std::string head;
  char c;
  if (::send(fd, req.data(), req.size(), MSG_NOSIGNAL) == ssize_t(req.size()))
    while (head.find("\r\n\r\n") == std::string::npos && ::recv(fd, &c, 1, 0) == 1) head += c;
  if (head.rfind("HTTP/1.1 101", 0) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

// True when the server closed `fd`: its buffered frames drain to end-of-file (bounded: 64 MB, 5 s).
bool closedByServer(int fd) {
  char buf[65536];
  size_t total = 0;
  const auto t0 = Clock::now();
  while (total < (64u << 20) && Clock::now() - t0 < std::chrono::seconds(5)) {
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    if (n == 0) return true;
    if (n < 0) return false;  // the receive timeout: still open
    total += size_t(n);
  }
  return false;
}

// Keeps a session running (run, wait for the end, reset, ...) until `stop`, at most 60 s.
void keepRunning(int port, const std::string& id, const std::map<std::string, std::string>& auth,
                 const std::atomic<bool>& stop) {
  webtest::HttpClient h(port);
  const auto t0 = Clock::now();
  while (!stop && Clock::now() - t0 < std::chrono::seconds(60)) {
    h.request("POST", "/api/sessions/" + id + "/run", "", auth);
    for (int i = 0; i < 3000 && !stop; ++i) {  // ≤ 60 s per run
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      const auto r = h.request("GET", "/api/sessions/" + id + "/state", "", auth);
      const json st = json::parse(r.body, nullptr, false);
      const std::string s = st.is_object() ? st.value("status", "") : "";
      if (s == "succeeded" || s == "failed" || s.empty()) break;
    }
    if (!stop) h.request("POST", "/api/sessions/" + id + "/reset", "", auth);
  }
}

std::vector<Clock::time_point> stateTimes(Inbox& in, Clock::time_point from, Clock::time_point to) {
  std::lock_guard<std::mutex> l(in.mu);
  std::vector<Clock::time_point> t;
  for (const auto& [when, m] : in.msgs)
    if (when >= from && when <= to && m.value("type", "") == "state") t.push_back(when);
  return t;
}

double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

} // namespace

// A client that completes the upgrade and never reads, while a run streams state at 32 Hz: a second
// client keeps receiving frames at the usual rate, the stalled one is closed once a frame has waited
// longer than the send deadline (2 s), and the server then stops promptly.
TEST(WebSocket, StalledReaderDelaysNoOneAndIsClosedAfterTheDeadline) {
  lcnp::web::ServerOptions o;
  o.port = 0;
  o.token = "tok-stall";
  lcnp::web::Server server(o);
  server.start();
  const std::map<std::string, std::string> auth = {{"Authorization", "Bearer tok-stall"}};
  const std::string id = createSession(server.port(), auth);
  ASSERT_FALSE(id.empty());
  std::atomic<bool> stop{false};
  std::thread runner(keepRunning, server.port(), id, auth, std::cref(stop));
  const std::string ws = "/api/sessions/" + id + "/ws?token=tok-stall";
  const auto t_connect = Clock::now();
  const int stalled = stalledClient(server.port(), ws);
  Inbox in;
  mg_connection* normal = connectWs(server.port(), ws, &in);
  EXPECT_GE(stalled, 0);
  EXPECT_NE(normal, nullptr);
  // Watch until 2 s after the stalled one is closed, at most 20 s: the server's send buffer of the
  // old default (autotuned up to 4 MB) held about 10 s of frames before its writes blocked.
  double closed_after = -1;
  while (Clock::now() - t_connect < std::chrono::seconds(20) &&
         (closed_after < 0 || seconds(Clock::now() - t_connect) < closed_after + 2)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (closed_after < 0 && server.webSocketClients() <= 1) closed_after = seconds(Clock::now() - t_connect);
  }
  const auto t_end = Clock::now();
  std::vector<Clock::time_point> t = stateTimes(in, t_connect + std::chrono::seconds(1), t_end);
  double max_gap = 0;
  for (size_t i = 1; i < t.size(); ++i) max_gap = std::max(max_gap, seconds(t[i] - t[i - 1]));
  const double window = seconds(t_end - t_connect) - 1;
  const double rate = double(t.size()) / window;
  std::printf("[ ws ] beside a stalled reader: %zu state frames in %.1f s (%.0f Hz), longest gap %.0f ms; stalled one "
              "closed after %.1f s\n", t.size(), window, rate, 1e3 * max_gap, closed_after);
  EXPECT_GE(rate, 20.0) << "the normal client's stream slowed down";
  EXPECT_LT(max_gap, 0.5) << "the normal client's stream stalled";
  EXPECT_GT(closed_after, 2.0) << "closed before the deadline could pass";
  EXPECT_LT(closed_after, 6.0) << "the stalled client was not closed within fill (≈ 1 s) + deadline (2 s) + slack";
  if (stalled >= 0) {
    EXPECT_TRUE(closedByServer(stalled)) << "its socket is still open";
    ::close(stalled);
  }
  stop = true;
  runner.join();
  if (normal) mg_close_connection(normal);
  const auto t_stop = Clock::now();
  server.stop();
  EXPECT_LT(seconds(Clock::now() - t_stop), 3.0) << "the server's stop waited";
}

// The server's stop while a client is stalled (its frame stuck in a full socket, the deadline far off).
TEST(WebSocket, ServerStopsPromptlyWithAStalledReader) {
  lcnp::web::ServerOptions o;
  o.port = 0;
  o.token = "tok-stop";
  o.ws_send_timeout_ms = 60000;
  lcnp::web::Server server(o);
  server.start();
  const std::map<std::string, std::string> auth = {{"Authorization", "Bearer tok-stop"}};
  const std::string id = createSession(server.port(), auth);
  ASSERT_FALSE(id.empty());
  std::atomic<bool> stop{false};
  std::thread runner(keepRunning, server.port(), id, auth, std::cref(stop));
  const int stalled = stalledClient(server.port(), "/api/sessions/" + id + "/ws?token=tok-stop");
  ASSERT_GE(stalled, 0);
  std::this_thread::sleep_for(std::chrono::seconds(4));  // its 256 KB send buffer fills within about 1 s
  EXPECT_EQ(server.webSocketClients(), 1u);
  stop = true;
  runner.join();
  const auto t_stop = Clock::now();
  server.stop();
  const double stop_s = seconds(Clock::now() - t_stop);
  std::printf("[ ws ] stop with a stalled reader: %.2f s\n", stop_s);
  EXPECT_LT(stop_s, 3.0) << "the server's stop waited for the stalled client";
  ::close(stalled);
}
