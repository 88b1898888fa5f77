// `lcnp serve` as a process: prints its URL at start, answers, stops cleanly on SIGTERM; refuses a
// non-loopback bind without a token (exit 2).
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

// Reads until `needle` appears or the time is up.
std::string readUntil(int fd, const std::string& needle, double timeout_s) {
  std::string got;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (got.find(needle) == std::string::npos && std::chrono::steady_clock::now() < end) {
    pollfd pf{fd, POLLIN, 0};
    if (::poll(&pf, 1, 100) <= 0) continue;
    char buf[512];
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n <= 0) break;
    got.append(buf, size_t(n));
  }
  return got;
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

} // namespace

TEST(ServeCli, PrintsUrlAnswersAndStopsOnSigterm) {
  Child c = spawn({"serve", "--port", "0"});
  ASSERT_GT(c.pid, 0);
  const std::string out = readUntil(c.out, "/\n", 10);
  const std::string pre = "LCNP Studio web client: http://127.0.0.1:";
  const size_t at = out.find(pre);
  ASSERT_NE(at, std::string::npos) << out;
  const int port = std::atoi(out.c_str() + at + pre.size());
  ASSERT_GT(port, 0);
  webtest::HttpClient h(port);
  EXPECT_EQ(h.request("GET", "/api/health").status, 200);
  h.close();
  ::kill(c.pid, SIGTERM);
  EXPECT_EQ(waitExit(c.pid, 10), 0);
  ::close(c.out);
}

TEST(ServeCli, NonLoopbackBindWithoutTokenExits2) {
  Child c = spawn({"serve", "--bind", "0.0.0.0", "--port", "0"});
  ASSERT_GT(c.pid, 0);
  const std::string out = readUntil(c.out, "token", 10);
  EXPECT_EQ(waitExit(c.pid, 10), 2);
  EXPECT_NE(out.find("--token"), std::string::npos) << out;
  ::close(c.out);
}

TEST(ServeCli, SceneFlagTakesACarSceneNameAndRefusesAnUnknownOne) {
  Child c = spawn({"serve", "--port", "0", "--scene", "parallel-park"});
  ASSERT_GT(c.pid, 0);
  const std::string out = readUntil(c.out, "/\n", 10);
  EXPECT_NE(out.find("(parallel-park)"), std::string::npos) << out;
  const std::string pre = "LCNP Studio web client: http://127.0.0.1:";
  const size_t at = out.find(pre);
  ASSERT_NE(at, std::string::npos) << out;
  webtest::HttpClient h(std::atoi(out.c_str() + at + pre.size()));
  const auto r = h.request("GET", "/api/sessions");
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
