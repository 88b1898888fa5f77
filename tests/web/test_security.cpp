// The server against a hostile web page and hostile clients (issue 20, "What a probe found"): a
// cross-site text/plain POST, a foreign Origin on /backend and /run, a foreign Host (DNS rebinding),
// WebSocket upgrades from a foreign Origin and from "null", civetweb's wildcard preflight, guessable
// session ids, and the E-STOP starved by open WebSockets and half-open clients. Each test fails
// against the server before the request gate (web/gate.h) and passes with it.
#include "tests/web/http_client.h"
#include "web/gate.h"
#include "web/server.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <set>
#include <string>
#include <thread>
#include <vector>

using nlohmann::json;
using webtest::HttpClient;
using webtest::HttpResult;
using Clock = std::chrono::steady_clock;

namespace {

const json kQuick = {{"grid_nx", 64}, {"grid_ny", 64}, {"grid_nt", 36}, {"push_levels", 1}, {"k", 2}, {"l", 3}};
const std::string kEvil = "http://evil.example";

// A server on 127.0.0.1 with the given token ("" = the loopback-only open mode) and options.
std::unique_ptr<lcnp::web::Server> startServer(const std::string& token,
                                               void (*tune)(lcnp::web::ServerOptions&) = nullptr) {
  lcnp::web::ServerOptions o;
  o.port = 0;
  o.token = token;
  if (tune) tune(o);
  auto s = std::make_unique<lcnp::web::Server>(o);
  s->start();
  return s;
}

std::string self(int port) { return "127.0.0.1:" + std::to_string(port); }

std::string createSession(HttpClient& h) {
  HttpResult r = h.request("POST", "/api/sessions", json{{"scene_id", "peg-in-hole"}, {"params", kQuick}}.dump());
  EXPECT_EQ(r.status, 201) << r.body;
  return r.status == 201 ? json::parse(r.body)["id"].get<std::string>() : "";
}

// The refusal is JSON naming why.
std::string reason(const HttpResult& r) {
  json j = json::parse(r.body, nullptr, false);
  return j.is_object() && j.contains("error") ? j["error"].get<std::string>() : "(no JSON reason: " + r.body + ")";
}

// A raw TCP connection to the server (for half-open clients and WebSocket handshakes).
int connectRaw(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  timeval tv{5, 0};
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(uint16_t(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

// Sends a WebSocket upgrade on `fd` and returns the answer's status line and headers (up to the blank
// line; the body of a refusal follows).
std::string upgrade(int fd, int port, const std::string& target, const std::string& extra_headers) {
  const std::string req = "GET " + target + " HTTP/1.1\r\nHost: " + self(port) +
                          "\r\nUpgrade: websocket\r\nConnection: Upgrade\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n"
                          "Sec-WebSocket-Version: 13\r\n" + extra_headers + "\r\n";
  if (::send(fd, req.data(), req.size(), MSG_NOSIGNAL) != ssize_t(req.size())) return "";
  std::string got;
  char c;
  while (got.find("\r\n\r\n") == std::string::npos && ::recv(fd, &c, 1, 0) == 1) got += c;
  return got;
}

int statusOf(const std::string& head) { return head.size() > 12 ? std::atoi(head.c_str() + 9) : 0; }

// One upgrade on a fresh connection: the status it gets.
int upgradeStatus(int port, const std::string& target, const std::string& extra_headers) {
  const int fd = connectRaw(port);
  const int st = statusOf(upgrade(fd, port, target, extra_headers));
  ::close(fd);
  return st;
}

} // namespace

// The probe: any web page could create a session with a "simple" (no preflight) text/plain POST.
TEST(WebSecurity, CrossSiteTextPlainPostCreatesNoSession) {
  auto server = startServer("");  // even in the open loopback mode
  HttpClient h(server->port());
  const std::string body = json{{"scene_id", "peg-in-hole"}}.dump();
  HttpResult cross = h.request("POST", "/api/sessions", body, {{"Content-Type", "text/plain"}, {"Origin", kEvil}});
  EXPECT_EQ(cross.status, 403) << cross.body;
  EXPECT_NE(reason(cross).find("evil.example"), std::string::npos) << reason(cross);
  // without an Origin (a non-browser client) the content type alone refuses it
  HttpResult plain = h.request("POST", "/api/sessions", body, {{"Content-Type", "text/plain"}});
  EXPECT_EQ(plain.status, 415) << plain.body;
  EXPECT_NE(reason(plain).find("application/json"), std::string::npos);
  for (const char* ct : {"application/x-www-form-urlencoded", "multipart/form-data; boundary=x"})
    EXPECT_EQ(h.request("POST", "/api/sessions", body, {{"Content-Type", ct}}).status, 415) << ct;
  HttpResult none = h.request("POST", "/api/sessions", body, {{"Content-Type", ""}});
  EXPECT_EQ(none.status, 415) << "a body without a Content-Type";
  EXPECT_EQ(server->api().sessions().size(), 0u);
  // the same page's own request (same origin, JSON) goes through
  HttpResult own = h.request("POST", "/api/sessions", body,
                             {{"Content-Type", "application/json; charset=utf-8"}, {"Origin", "http://" + self(server->port())}});
  EXPECT_EQ(own.status, 201) << own.body;
}

// The probe: a foreign page switched a session to the rig and started a run (the arm moved).
TEST(WebSecurity, ForeignOriginCannotSwitchTheBackendOrRun) {
  auto server = startServer("tok-origin");
  HttpClient h(server->port());
  h.setHeader("Authorization", "Bearer tok-origin");  // even a page that somehow had the token
  const std::string id = createSession(h);
  ASSERT_FALSE(id.empty());
  ASSERT_EQ(h.request("POST", "/api/sessions/" + id + "/plan").status, 200);
  for (const std::string& origin : std::vector<std::string>{kEvil, std::string("null"), "http://localhost:" + std::to_string(server->port()),
                                    "https://" + self(server->port())}) {
    HttpResult b = h.request("POST", "/api/sessions/" + id + "/backend", R"({"name": "rig", "options": {"address": "127.0.0.1:1"}})",
                             {{"Origin", origin}});
    EXPECT_EQ(b.status, 403) << origin << ": " << b.body;
    HttpResult run = h.request("POST", "/api/sessions/" + id + "/run", "", {{"Origin", origin}});
    EXPECT_EQ(run.status, 403) << origin << ": " << run.body;
    EXPECT_EQ(h.request("DELETE", "/api/sessions/" + id, "", {{"Origin", origin}}).status, 403) << origin;
  }
  HttpResult st = h.request("GET", "/api/sessions/" + id + "/state");
  ASSERT_EQ(st.status, 200);
  EXPECT_EQ(json::parse(st.body)["backend"], "sim");
  EXPECT_NE(json::parse(st.body)["status"], "running");
  // a listed origin passes and may read the answer (CORS), a same-origin page passes without CORS
  auto listed = startServer("tok-origin", [](lcnp::web::ServerOptions& o) { o.allow_origins = {"http://lab.example:9000"}; });
  HttpClient l(listed->port());
  l.setHeader("Authorization", "Bearer tok-origin");
  HttpResult ok = l.request("POST", "/api/sessions", json{{"scene_id", "gap"}}.dump(), {{"Origin", "http://lab.example:9000"}});
  EXPECT_EQ(ok.status, 201) << ok.body;
  EXPECT_EQ(ok.headers["access-control-allow-origin"], "http://lab.example:9000");
  HttpResult same = l.request("POST", "/api/sessions", json{{"scene_id", "gap"}}.dump(), {{"Origin", "http://" + self(listed->port())}});
  EXPECT_EQ(same.status, 201) << same.body;
  EXPECT_EQ(same.headers.count("access-control-allow-origin"), 0u);
}

// The probe: "Host: evil.example:P" was answered as usual, so a DNS-rebinding page could read and drive.
TEST(WebSecurity, ForeignHostIsRefused) {
  auto server = startServer("");
  const std::string port = std::to_string(server->port());
  HttpClient h(server->port());
  for (const std::string& host : std::vector<std::string>{"evil.example:" + port, "evil.example", "127.0.0.1.evil.example:" + port, "localhost.:" + port}) {
    HttpResult r = h.request("GET", "/api/health", "", {{"Host", host}});
    EXPECT_EQ(r.status, 403) << host << ": " << r.body;
    EXPECT_NE(reason(r).find("Host"), std::string::npos) << reason(r);
    EXPECT_EQ(h.request("GET", "/", "", {{"Host", host}}).status, 403) << "the page too: " << host;
    EXPECT_EQ(h.request("POST", "/api/sessions", R"({"scene_id": "gap"})", {{"Host", host}}).status, 403) << host;
  }
  HttpClient raw(server->port());
  EXPECT_EQ(raw.raw("GET /api/health HTTP/1.0\r\n\r\n").status, 403) << "no Host header at all";
  for (const std::string& host : std::vector<std::string>{"127.0.0.1:" + port, "127.0.0.1", "localhost:" + port, "LOCALHOST", "localhost:80"})
    EXPECT_EQ(h.request("GET", "/api/health", "", {{"Host", host}}).status, 200) << host;
  EXPECT_EQ(server->api().sessions().size(), 0u);
  // --allow-host adds a name
  auto named = startServer("", [](lcnp::web::ServerOptions& o) { o.allow_hosts = {"studio.lan"}; });
  HttpClient n(named->port());
  EXPECT_EQ(n.request("GET", "/api/health", "", {{"Host", "studio.lan:" + std::to_string(named->port())}}).status, 200);
  EXPECT_EQ(n.request("GET", "/api/health", "", {{"Host", "other.lan"}}).status, 403);
}

// The probe: the WebSocket upgrade answered 101 for a foreign Origin and for "Origin: null".
TEST(WebSecurity, WebSocketUpgradeChecksOriginTokenAndSession) {
  auto server = startServer("tok-ws");
  const int port = server->port();
  HttpClient h(port);
  h.setHeader("Authorization", "Bearer tok-ws");
  const std::string id = createSession(h);
  ASSERT_FALSE(id.empty());
  const std::string ws = "/api/sessions/" + id + "/ws?token=tok-ws";
  EXPECT_EQ(upgradeStatus(port, ws, "Origin: " + kEvil + "\r\n"), 403);
  EXPECT_EQ(upgradeStatus(port, ws, "Origin: null\r\n"), 403);
  EXPECT_EQ(upgradeStatus(port, "/api/sessions/" + id + "/ws", "Origin: http://" + self(port) + "\r\n"), 401) << "no token";
  EXPECT_EQ(upgradeStatus(port, "/api/sessions/" + id + "/ws?token=wrong", ""), 401);
  EXPECT_EQ(upgradeStatus(port, "/api/sessions/nope/ws?token=tok-ws", ""), 404);
  EXPECT_EQ(upgradeStatus(port, ws, "Origin: http://" + self(port) + "\r\n"), 101) << "the page's own origin";
  EXPECT_EQ(upgradeStatus(port, "/api/sessions/" + id + "/ws", "Authorization: Bearer tok-ws\r\n"), 101) << "a non-browser client";
  // the refusal is readable JSON
  const int fd = connectRaw(port);
  const std::string head = upgrade(fd, port, ws, "Origin: null\r\n");
  char buf[512];
  const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
  ::close(fd);
  EXPECT_NE(head.find("application/json"), std::string::npos) << head;
  EXPECT_NE(std::string(buf, size_t(std::max<ssize_t>(n, 0))).find("\"error\""), std::string::npos);
}

// The probe: civetweb answered preflights itself with "Access-Control-Allow-Origin: *" and echoed the
// asked methods and headers.
TEST(WebSecurity, PreflightHasNoWildcardAndOnlyAllowedOriginsGetCors) {
  auto server = startServer("tok-pf", [](lcnp::web::ServerOptions& o) { o.allow_origins = {"http://lab.example:9000"}; });
  HttpClient h(server->port());
  const std::map<std::string, std::string> ask = {{"Access-Control-Request-Method", "POST"},
                                                  {"Access-Control-Request-Headers", "content-type, x-evil"}};
  auto with = [&](const std::string& origin) {
    auto m = ask;
    m["Origin"] = origin;
    return m;
  };
  HttpResult evil = h.request("OPTIONS", "/api/sessions", "", with(kEvil));
  EXPECT_EQ(evil.status, 403) << evil.body;
  EXPECT_EQ(evil.headers.count("access-control-allow-origin"), 0u) << evil.headers["access-control-allow-origin"];
  EXPECT_EQ(evil.headers.count("access-control-allow-methods"), 0u);
  HttpResult null_origin = h.request("OPTIONS", "/api/sessions/x/run", "", with("null"));
  EXPECT_EQ(null_origin.status, 403);
  EXPECT_EQ(null_origin.headers.count("access-control-allow-origin"), 0u);
  HttpResult listed = h.request("OPTIONS", "/api/sessions", "", with("http://lab.example:9000"));
  EXPECT_EQ(listed.status, 204);
  EXPECT_EQ(listed.headers["access-control-allow-origin"], "http://lab.example:9000");
  EXPECT_EQ(listed.headers["access-control-allow-headers"].find("x-evil"), std::string::npos) << "no echo of asked headers";
  EXPECT_NE(listed.headers["access-control-allow-headers"].find("Authorization"), std::string::npos);
  EXPECT_EQ(listed.headers["vary"], "Origin");
  // and no answer anywhere carries a wildcard
  for (const std::string target : {"/", "/api/health", "/nope", "/api/sessions"})
    for (const std::string m : {"GET", "OPTIONS", "POST"}) {
      HttpResult r = h.request(m, target, m == "POST" ? "{}" : "", with(kEvil));
      EXPECT_NE(r.status, 0) << m << " " << target;
      EXPECT_NE(r.headers["access-control-allow-origin"], "*") << m << " " << target;
    }
}

// The probe: ids came from mt19937_64 seeded with one 32-bit random_device draw, plus a counter.
TEST(WebSecurity, SessionIdsAre128RandomBits) {
  lcnp::web::SessionRegistry reg(400, 3600);
  std::vector<std::string> ids;
  for (int i = 0; i < 300; ++i) ids.push_back(reg.add(std::make_unique<lcnp::Session>()));
  std::set<std::string> distinct(ids.begin(), ids.end());
  EXPECT_EQ(distinct.size(), ids.size());
  std::vector<int> ones(128, 0);
  for (const std::string& id : ids) {
    ASSERT_EQ(id.size(), 32u) << id << ": 128 bits are 32 hex digits";
    for (size_t d = 0; d < 32; ++d) {
      const char c = id[d];
      ASSERT_TRUE((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f')) << id;
      const int v = c <= '9' ? c - '0' : c - 'a' + 10;
      for (int b = 0; b < 4; ++b) ones[d * 4 + size_t(b)] += (v >> (3 - b)) & 1;
    }
  }
  // every bit position is a fair coin: 300 draws, sd 8.7; a counter's or a short seed's bits are not
  for (size_t b = 0; b < 128; ++b) {
    EXPECT_GT(ones[b], 90) << "bit " << b;
    EXPECT_LT(ones[b], 210) << "bit " << b;
  }
}

// The probe: GET /api/sessions listed every id to any client. With a token (lcnp serve's default) it
// is refused without it; the token is accepted as a Bearer or an X-LCNP-Token header only.
TEST(WebSecurity, EveryApiRouteNeedsTheToken) {
  auto server = startServer("tok-list");
  HttpClient h(server->port());
  HttpClient owner(server->port());
  owner.setHeader("Authorization", "Bearer tok-list");
  const std::string id = createSession(owner);
  ASSERT_FALSE(id.empty());
  for (const std::string& target : std::vector<std::string>{"/api/sessions", "/api/health", "/api/scenes", "/api/sessions/" + id,
                                    "/api/sessions/" + id + "/state", "/api/sessions?token=tok-list"}) {
    HttpResult r = h.request("GET", target);
    EXPECT_EQ(r.status, 401) << target;
    EXPECT_EQ(r.body.find(id), std::string::npos) << target;
    EXPECT_EQ(r.headers["www-authenticate"], "Bearer");
  }
  EXPECT_EQ(h.request("POST", "/api/sessions/" + id + "/estop").status, 401);
  EXPECT_EQ(h.request("GET", "/api/sessions", "", {{"Authorization", "Bearer tok-lis"}}).status, 401);
  EXPECT_EQ(h.request("GET", "/api/sessions", "", {{"X-LCNP-Token", "tok-list"}}).status, 200);
  EXPECT_EQ(owner.request("GET", "/api/sessions").status, 200);
  EXPECT_EQ(h.request("GET", "/").status, 200) << "the page itself needs no token";
}

// The probe: 8 open WebSockets or 8 slow clients held all 8 workers and /estop timed out.
TEST(WebSecurity, EstopAndStateAnswerWithManyWebSocketsAndHalfOpenClients) {
  auto server = startServer("tok-es");
  const int port = server->port();
  HttpClient h(port);
  h.setHeader("Authorization", "Bearer tok-es");
  const std::string id = createSession(h);
  ASSERT_FALSE(id.empty());
  std::vector<int> held;
  for (int i = 0; i < 12; ++i) {  // more open WebSockets than the old 8 workers
    const int fd = connectRaw(port);
    ASSERT_EQ(statusOf(upgrade(fd, port, "/api/sessions/" + id + "/ws?token=tok-es", "")), 101) << i;
    held.push_back(fd);
  }
  for (int i = 0; i < 12; ++i) {  // and more half-open clients: a request begun and never finished
    const int fd = connectRaw(port);
    ASSERT_GE(fd, 0);
    const std::string part = i % 2 ? "POST /api/sessions/" + id + "/estop HTTP/1.1\r\nHost: 127.0" : "";
    if (!part.empty()) ::send(fd, part.data(), part.size(), MSG_NOSIGNAL);
    held.push_back(fd);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // the workers have taken them
  EXPECT_EQ(server->webSocketClients(), 12u);
  for (int round = 0; round < 3; ++round) {
    HttpClient fresh(port);
    fresh.setHeader("Authorization", "Bearer tok-es");
    const auto t0 = Clock::now();
    HttpResult e = fresh.request("POST", "/api/sessions/" + id + "/estop");
    const double estop_s = std::chrono::duration<double>(Clock::now() - t0).count();
    EXPECT_EQ(e.status, 200) << e.body;
    EXPECT_LT(estop_s, 1.0);
    const auto t1 = Clock::now();
    HttpResult st = fresh.request("GET", "/api/sessions/" + id + "/state");
    EXPECT_EQ(st.status, 200);
    EXPECT_LT(std::chrono::duration<double>(Clock::now() - t1).count(), 1.0);
  }
  for (int fd : held) ::close(fd);
}

// Past the WebSocket cap an upgrade gets a clear 503 (the workers stay for HTTP), and the E-STOP is
// also a message on an already-open WebSocket, which needs no free worker at all.
TEST(WebSecurity, WebSocketCapAndEstopOverAnOpenSocket) {
  auto server = startServer("tok-cap", [](lcnp::web::ServerOptions& o) { o.max_ws_clients = 3; });
  const int port = server->port();
  HttpClient h(port);
  h.setHeader("Authorization", "Bearer tok-cap");
  const std::string id = createSession(h);
  ASSERT_FALSE(id.empty());
  const std::string ws = "/api/sessions/" + id + "/ws?token=tok-cap";
  std::vector<int> held;
  for (int i = 0; i < 3; ++i) {
    held.push_back(connectRaw(port));
    ASSERT_EQ(statusOf(upgrade(held.back(), port, ws, "")), 101);
  }
  EXPECT_EQ(upgradeStatus(port, ws, ""), 503);
  // {"cmd": "estop"} as a masked text frame on the first socket: the reply is a result
  const std::string cmd = R"({"cmd":"estop"})";
  std::string frame = {char(0x81), char(0x80 | cmd.size()), 1, 2, 3, 4};
  for (size_t i = 0; i < cmd.size(); ++i) frame += char(cmd[i] ^ char(1 + i % 4));
  ASSERT_EQ(::send(held[0], frame.data(), frame.size(), MSG_NOSIGNAL), ssize_t(frame.size()));
  std::string got;
  char buf[4096];
  const auto t0 = Clock::now();
  while (got.find("\"type\":\"result\"") == std::string::npos && Clock::now() - t0 < std::chrono::seconds(3)) {
    const ssize_t n = ::recv(held[0], buf, sizeof buf, 0);
    if (n <= 0) break;
    got.append(buf, size_t(n));
  }
  EXPECT_NE(got.find("\"type\":\"result\""), std::string::npos) << got.substr(0, 300);
  for (int fd : held) ::close(fd);
}

// The gate alone: Host parsing.
TEST(WebGate, HostNames) {
  using lcnp::web::hostName;
  EXPECT_EQ(hostName("127.0.0.1:8080"), "127.0.0.1");
  EXPECT_EQ(hostName("[::1]:80"), "::1");
  EXPECT_EQ(hostName("[::1]"), "::1");
  EXPECT_EQ(hostName("LocalHost"), "localhost");
  EXPECT_FALSE(hostName("").has_value());
  EXPECT_FALSE(hostName("a:").has_value());
  EXPECT_FALSE(hostName("a:80x").has_value());
  EXPECT_FALSE(hostName("[::1").has_value());
  EXPECT_FALSE(hostName("a b").has_value());
  EXPECT_FALSE(hostName("evil@127.0.0.1").has_value());
}

// The gate alone: the order of the checks and the content-type rule.
TEST(WebGate, OrderAndContentType) {
  using namespace lcnp::web;
  GateOptions opt;
  opt.hosts = {"localhost", "127.0.0.1"};
  opt.token = "t0k";
  GateRequest r;
  r.method = "POST";
  r.path = "/api/sessions";
  r.host = "127.0.0.1:8080";
  r.authorization = "Bearer t0k";
  r.has_body = true;
  r.content_type = "Application/JSON ; charset=utf-8";
  EXPECT_TRUE(checkRequest(opt, r).pass());
  r.content_type = "application/jsonx";
  EXPECT_EQ(checkRequest(opt, r).status, 415);
  r.content_type.reset();
  EXPECT_EQ(checkRequest(opt, r).status, 415) << "a body without a type";
  r.has_body = false;
  EXPECT_TRUE(checkRequest(opt, r).pass()) << "a bodyless POST needs no type";
  r.authorization = "Bearer t0";
  EXPECT_EQ(checkRequest(opt, r).status, 401) << "the token before the content type";
  r.origin = "http://evil.example";
  EXPECT_EQ(checkRequest(opt, r).status, 403) << "the Origin before the token";
  r.host = "evil.example";
  const GateVerdict host = checkRequest(opt, r);
  EXPECT_EQ(host.status, 403) << "the Host first";
  EXPECT_NE(host.why.find("Host"), std::string::npos);
  // a GET of the page passes with a foreign Origin (it holds no data), a GET of /api does not
  GateRequest page;
  page.method = "GET";
  page.path = "/app.js";
  page.host = "localhost:8080";
  page.origin = "http://evil.example";
  EXPECT_TRUE(checkRequest(opt, page).pass());
  page.path = "/api/health";
  page.authorization = "Bearer t0k";
  EXPECT_EQ(checkRequest(opt, page).status, 403);
  page.origin = "http://localhost:8080";
  EXPECT_TRUE(checkRequest(opt, page).pass());
  // the query token counts on the WebSocket upgrade only
  page.authorization.reset();
  page.query = "a=1&token=t0k";
  EXPECT_EQ(checkRequest(opt, page).status, 401);
  page.websocket = true;
  EXPECT_TRUE(checkRequest(opt, page).pass());
}
