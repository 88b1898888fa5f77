// The per-session WebSocket: the state on connect and on change, ≥ 30 Hz while a run goes, the same
// JSON commands as POST /command, and refusal without the token or for an unknown session.
#include "tests/web/http_client.h"
#include "web/server.h"

#include <civetweb.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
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
