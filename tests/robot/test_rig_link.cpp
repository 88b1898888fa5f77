// The line transport: messages both ways, heartbeats keep an idle link up, a silent peer or a
// closed one is noticed within the timeout, and a malformed line is answered with an error.
#include "core/robot/rig_link.h"

#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>

using namespace lcnp;
using Clock = std::chrono::steady_clock;

namespace {

struct Inbox {
  std::mutex mu;
  std::condition_variable cv;
  std::vector<RigMessage> got;
  std::string closed;
  bool wait(const std::function<bool()>& pred, int ms) {
    std::unique_lock<std::mutex> l(mu);
    return cv.wait_for(l, std::chrono::milliseconds(ms), pred);
  }
  RigLink::OnMessage onMessage() {
    return [this](const RigMessage& m) {
      std::lock_guard<std::mutex> l(mu);
      got.push_back(m);
      cv.notify_all();
    };
  }
  RigLink::OnClose onClose() {
    return [this](const std::string& why) {
      std::lock_guard<std::mutex> l(mu);
      closed = why;
      cv.notify_all();
    };
  }
  int count(const std::string& type) {
    std::lock_guard<std::mutex> l(mu);
    int n = 0;
    for (auto& m : got) n += rigMessageType(m) == type;
    return n;
  }
};

RigLinkOptions fast() {
  RigLinkOptions o;
  o.heartbeat_ms = 50;
  o.timeout_ms = 300;
  return o;
}

} // namespace

TEST(RigLink, MessagesBothWaysAndHeartbeatsKeepItUp) {
  TcpListener srv("127.0.0.1", 0);
  ASSERT_GT(srv.port(), 0);
  std::string err;
  LineSocket cs = connectTcp("127.0.0.1", srv.port(), 1000, &err);
  ASSERT_TRUE(cs.valid()) << err;
  LineSocket ss = srv.accept(1000);
  ASSERT_TRUE(ss.valid());
  Inbox a, b;
  auto hb = [] { return RigMessage(RigHeartbeat{0, 0}); };
  RigLink la(std::move(cs), fast(), a.onMessage(), a.onClose(), hb);
  RigLink lb(std::move(ss), fast(), b.onMessage(), b.onClose(), hb);
  la.send(RigStatusRequest{});
  lb.send(RigAck{5, 1.0});
  auto has = [](Inbox& x, const char* type) {
    for (auto& m : x.got)
      if (rigMessageType(m) == type) return true;
    return false;
  };
  EXPECT_TRUE(b.wait([&] { return has(b, "status_request"); }, 1000));
  EXPECT_TRUE(a.wait([&] { return has(a, "ack"); }, 1000));
  // idle for three timeouts: the heartbeats keep both ends up
  std::this_thread::sleep_for(std::chrono::milliseconds(900));
  EXPECT_TRUE(la.open());
  EXPECT_TRUE(lb.open());
  EXPECT_GE(a.count("heartbeat"), 5);
  EXPECT_LT(la.msSinceReceive(), 200);
}

TEST(RigLink, ASilentPeerTimesOutAndAClosedOneIsNoticed) {
  TcpListener srv("127.0.0.1", 0);
  std::string err;
  LineSocket cs = connectTcp("127.0.0.1", srv.port(), 1000, &err);
  ASSERT_TRUE(cs.valid()) << err;
  LineSocket silent = srv.accept(1000);  // accepted, never written to
  ASSERT_TRUE(silent.valid());
  Inbox a;
  const auto t0 = Clock::now();
  RigLink la(std::move(cs), fast(), a.onMessage(), a.onClose());
  ASSERT_TRUE(a.wait([&] { return !a.closed.empty(); }, 2000));
  const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  EXPECT_NE(a.closed.find("heartbeat timeout"), std::string::npos) << a.closed;
  EXPECT_GE(ms, 290);
  EXPECT_LT(ms, 1000);
  for (int i = 0; i < 100 && la.open(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  EXPECT_FALSE(la.open()) << "closed right after its callback";

  LineSocket cs2 = connectTcp("127.0.0.1", srv.port(), 1000, &err);
  LineSocket ss2 = srv.accept(1000);
  ASSERT_TRUE(cs2.valid() && ss2.valid());
  Inbox b;
  RigLink lb(std::move(cs2), fast(), b.onMessage(), b.onClose());
  ss2.close();  // the peer goes away
  ASSERT_TRUE(b.wait([&] { return !b.closed.empty(); }, 1000));
  EXPECT_NE(b.closed.find("closed"), std::string::npos) << b.closed;
}

TEST(RigLink, AMalformedLineIsAnsweredWithAnError) {
  TcpListener srv("127.0.0.1", 0);
  std::string err;
  LineSocket raw = connectTcp("127.0.0.1", srv.port(), 1000, &err);
  LineSocket ss = srv.accept(1000);
  ASSERT_TRUE(raw.valid() && ss.valid());
  Inbox b;
  RigLink lb(std::move(ss), fast(), b.onMessage(), b.onClose());
  ASSERT_TRUE(raw.sendLine(R"({"type": "joint_command", "id": 1, "target": [1]})", 500));
  std::string line;
  bool got_error = false;
  for (int i = 0; i < 20 && !got_error; ++i) {
    if (raw.readLine(line, 100) != ReadResult::Line) continue;
    RigMessage m = parseRigLine(line);
    if (auto e = std::get_if<RigError>(&m)) {
      got_error = true;
      EXPECT_NE(e->reason.find("/target"), std::string::npos) << e->reason;
    }
  }
  EXPECT_TRUE(got_error);
  EXPECT_EQ(lb.malformedLines(), 1);
  EXPECT_TRUE(b.got.empty());
}

TEST(RigLink, ConnectingToNothingFailsWithinTheTimeout) {
  int port;
  {
    TcpListener probe("127.0.0.1", 0);
    port = probe.port();
  }
  std::string err;
  const auto t0 = Clock::now();
  LineSocket s = connectTcp("127.0.0.1", port, 500, &err);
  EXPECT_FALSE(s.valid());
  EXPECT_NE(err.find("cannot connect"), std::string::npos) << err;
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - t0).count(), 1.0);
  EXPECT_THROW(TcpListener("not-an-ip", 0), std::runtime_error);
}
