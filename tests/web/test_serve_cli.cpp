// `lcnp serve` as a process: prints its URL (carrying a fresh random token) at start, answers only
// with that token, stops cleanly on SIGTERM; refuses --no-token off loopback (exit 2).
#include "tests/web/http_client.h"

#include <gtest/gtest.h>

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>

#include <chrono>
#include <string>
#include <thread>

namespace {

const std::string kLcnp = std::string(LCNP_BINARY_DIR) + "/app/lcnp";

struct Child {
  pid_t pid = -1;
  int out = -1;  // its stdout+stderr
};

Child spawn(std::vector<std::string> args) {
  int p[2];
  if (::pipe(p) != 0) return {};
  Child c;
  c.pid = ::fork();
  if (c.pid == 0) {
    ::dup2(p[1], 1);
    ::dup2(p[1], 2);
    ::close(p[0]);
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(kLcnp.c_str()));
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(kLcnp.c_str(), argv.data());
    ::_exit(127);
  }
  ::close(p[1]);
  c.out = p[0];
  return c;
}

// Reads until `done(got)` holds, the stream ends or the time is up.
template <class Done>
std::string readWhileNot(int fd, Done done, double timeout_s) {
  std::string got;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!done(got) && std::chrono::steady_clock::now() < end) {
    pollfd pf{fd, POLLIN, 0};
    if (::poll(&pf, 1, 100) <= 0) continue;
    char buf[512];
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n <= 0) break;
    got.append(buf, size_t(n));
  }
  return got;
}

// Reads until `needle` appears or the time is up.
std::string readUntil(int fd, const std::string& needle, double timeout_s) {
  return readWhileNot(fd, [&](const std::string& got) { return got.find(needle) != std::string::npos; }, timeout_s);
}

int waitExit(pid_t pid, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  int st = 0;
  while (std::chrono::steady_clock::now() < end) {
    if (::waitpid(pid, &st, WNOHANG) == pid) return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, &st, 0);
  return -1;
}

// The printed "LCNP Studio web client: http://127.0.0.1:PORT/?token=T" line: port and token.
struct Printed {
  int port = 0;
  std::string token;
};

// Reads until the URL line is complete (or the time is up).
std::string readUrlLine(int fd, double timeout_s) {
  auto complete = [](const std::string& got) {
    const size_t at = got.find("LCNP Studio web client: ");
    return at != std::string::npos && got.find('\n', at) != std::string::npos;
  };
  return readWhileNot(fd, complete, timeout_s);
}

Printed parseUrl(const std::string& out) {
  const std::string pre = "LCNP Studio web client: http://127.0.0.1:";
  const size_t at = out.find(pre);
  if (at == std::string::npos) return {};
  Printed p;
  p.port = std::atoi(out.c_str() + at + pre.size());
  const size_t eol = out.find('\n', at);
  const std::string line = out.substr(at, eol == std::string::npos ? std::string::npos : eol - at);
  const size_t t = line.find("/?token=");
  if (t != std::string::npos) p.token = line.substr(t + 8);
  return p;
}

} // namespace

TEST(ServeCli, PrintsUrlWithARandomTokenAnswersAndStopsOnSigterm) {
  Child c = spawn({"serve", "--port", "0"});
  ASSERT_GT(c.pid, 0);
  const std::string out = readUrlLine(c.out, 10);
  const Printed p = parseUrl(out);
  ASSERT_GT(p.port, 0) << out;
  // 128 bits from the kernel: 32 hex digits, different on every start
  ASSERT_EQ(p.token.size(), 32u) << out;
  EXPECT_EQ(p.token.find_first_not_of("0123456789abcdef"), std::string::npos) << p.token;
  webtest::HttpClient h(p.port);
  EXPECT_EQ(h.request("GET", "/api/health").status, 401);
  EXPECT_EQ(h.request("GET", "/api/sessions").status, 401) << "the session list needs the token";
  EXPECT_EQ(h.request("GET", "/api/health", "", {{"Authorization", "Bearer " + p.token}}).status, 200);
  EXPECT_EQ(h.request("GET", "/").status, 200) << "the page loads without it";
  h.close();
  Child second = spawn({"serve", "--port", "0"});
  const Printed q = parseUrl(readUrlLine(second.out, 10));
  EXPECT_EQ(q.token.size(), 32u);
  EXPECT_NE(q.token, p.token);
  ::kill(second.pid, SIGTERM);
  EXPECT_EQ(waitExit(second.pid, 10), 0);
  ::close(second.out);
  ::kill(c.pid, SIGTERM);
  EXPECT_EQ(waitExit(c.pid, 10), 0);
  ::close(c.out);
}

TEST(ServeCli, GivenTokenAndNoTokenOnlyOnLoopback) {
  Child c = spawn({"serve", "--port", "0", "--token", "given-token"});
  const Printed p = parseUrl(readUrlLine(c.out, 10));
  ASSERT_GT(p.port, 0);
  EXPECT_EQ(p.token, "given-token");
  webtest::HttpClient h(p.port);
  EXPECT_EQ(h.request("GET", "/api/sessions", "", {{"Authorization", "Bearer given-token"}}).status, 200);
  h.close();
  ::kill(c.pid, SIGTERM);
  EXPECT_EQ(waitExit(c.pid, 10), 0);
  ::close(c.out);

  Child open = spawn({"serve", "--port", "0", "--no-token"});
  const std::string out = readUrlLine(open.out, 10);
  const Printed o = parseUrl(out);
  ASSERT_GT(o.port, 0) << out;
  EXPECT_TRUE(o.token.empty()) << out;
  webtest::HttpClient ho(o.port);
  EXPECT_EQ(ho.request("GET", "/api/health").status, 200);
  EXPECT_EQ(ho.request("GET", "/api/health", "", {{"Host", "evil.example"}}).status, 403) << "the gate still holds";
  ho.close();
  ::kill(open.pid, SIGTERM);
  EXPECT_EQ(waitExit(open.pid, 10), 0);
  ::close(open.out);

  // never binds: refused before listening
  Child bad = spawn({"serve", "--bind", "0.0.0.0", "--port", "0", "--no-token"});
  const std::string err = readUntil(bad.out, "loopback", 10);
  EXPECT_EQ(waitExit(bad.pid, 10), 2);
  EXPECT_NE(err.find("--no-token"), std::string::npos) << err;
  ::close(bad.out);
}

TEST(ServeCli, SceneFlagTakesACarSceneNameAndRefusesAnUnknownOne) {
  Child c = spawn({"serve", "--port", "0", "--scene", "parallel-park"});
  ASSERT_GT(c.pid, 0);
  const std::string out = readUrlLine(c.out, 10);
  EXPECT_NE(out.find("(parallel-park)"), std::string::npos) << out;
  const Printed p = parseUrl(out);
  ASSERT_GT(p.port, 0) << out;
  webtest::HttpClient h(p.port);
  const auto r = h.request("GET", "/api/sessions", "", {{"Authorization", "Bearer " + p.token}});
  EXPECT_EQ(r.status, 200);
  EXPECT_NE(r.body.find("\"car\""), std::string::npos) << "the first session is a car-domain one: " << r.body;
  h.close();
  ::kill(c.pid, SIGTERM);
  EXPECT_EQ(waitExit(c.pid, 10), 0);
  ::close(c.out);

  Child bad = spawn({"serve", "--port", "0", "--scene", "no-such-scene"});
  const std::string err = readUntil(bad.out, "library", 10);
  EXPECT_EQ(waitExit(bad.pid, 10), 2);
  EXPECT_NE(err.find("no-such-scene"), std::string::npos) << err;
  ::close(bad.out);
}
