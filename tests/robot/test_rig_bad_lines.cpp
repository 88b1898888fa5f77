// No rig line ends a process (issue 20): a number out of double range, a parse error quoting bytes
// that are not UTF-8, a joint_command whose speed scales the rates to nothing, integers out of their
// field's range and 100,000 levels of nesting are each a protocol error answered with the reason —
// by the parser, by RigLink (whose handler may also throw), by the virtual rig and by the engine's
// RigClient — and the link keeps working afterwards.
#include "rig_test_util.h"

#include "core/robot/rig_client.h"
#include "core/util/error.h"

#include <gtest/gtest.h>

#include <stdexcept>

using namespace lcnp;
using namespace lcnp::test;

namespace {

struct BadLine {
  const char* name;
  std::string line;
  const char* reason;  // a part of the reason it must give
};

std::vector<BadLine> badLines() {
  return {
      {"number-overflow", R"({"type": "heartbeat", "seq": 1, "t": 1e999})", "not a finite number"},
      {"invalid-utf8", "\"ok\xc3\"", "\\xc3"},
      {"invalid-utf8-key", "{\"type\": \"hello\", \"n\xff\": 1}", "\\xff"},
      {"tiny-speed", R"({"type": "joint_command", "id": 4, "target": [0, 0, 0, 0, 0, 0], "speed": 1e-300})", "/speed"},
      {"huge-width", R"({"type": "frame", "id": 1, "stamp_s": 0, "width": 4294967297, "height": 2, "encoding": "png", "data": ""})",
       "/width"},
      {"huge-unsigned", R"({"type": "ack", "id": 18446744073709551615})", "/id"},
      {"heartbeat-ms", R"({"type": "hello", "protocol": 1, "heartbeat_ms": 4294967297})", "/heartbeat_ms"},
      {"deep", std::string(100000, '[') + std::string(100000, ']'), "deeper than 64"},
      {"deep-object", "{\"type\": \"status\", \"joints\": " + std::string(1000, '[') + std::string(1000, ']') + "}",
       "/joints/0/0"},
  };
}

// What the peer answered to each line, in order.
std::vector<std::string> errorsFor(LineSocket& raw, size_t want) {
  std::vector<std::string> out;
  std::string line;
  for (int i = 0; i < 400 && out.size() < want; ++i) {
    if (raw.readLine(line, 25) != ReadResult::Line) continue;
    RigMessage m = parseRigLine(line);  // each answer is itself a valid line
    if (auto e = std::get_if<RigError>(&m)) out.push_back(e->reason);
  }
  return out;
}

} // namespace

TEST(RigBadLines, EachIsAnInputErrorWhoseReplyEncodes) {
  for (const BadLine& b : badLines()) {
    try {
      parseRigLine(b.line);
      ADD_FAILURE() << b.name << ": parsed";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(b.reason), std::string::npos) << b.name << ": " << e.what();
      const std::string reply = encodeRigLine(RigError{e.what()});  // threw type_error 316 on "ok\xc3"
      EXPECT_EQ(std::get<RigError>(parseRigLine(reply)).reason, e.what()) << b.name;
    } catch (const std::exception& e) {
      ADD_FAILURE() << b.name << ": threw " << typeid(e).name() << " " << e.what();
    }
  }
}

TEST(RigBadLines, AHandlerThatThrowsIsAnErrorReplyNotAnAbort) {
  TcpListener srv("127.0.0.1", 0);
  std::string err;
  LineSocket raw = connectTcp("127.0.0.1", srv.port(), 1000, &err);
  LineSocket ss = srv.accept(1000);
  ASSERT_TRUE(raw.valid() && ss.valid());
  std::atomic<int> handled{0};
  RigLink link(
      std::move(ss), {}, [&](const RigMessage&) {
        ++handled;
        throw std::invalid_argument("planSegment: rates must be positive");
      },
      {});
  ASSERT_TRUE(raw.sendLine(R"({"type": "status_request"})", 500));
  ASSERT_TRUE(raw.sendLine(R"({"type": "estop"})", 500));
  const auto errs = errorsFor(raw, 2);
  ASSERT_EQ(errs.size(), 2u);
  EXPECT_NE(errs[0].find("cannot act on the status_request line: planSegment"), std::string::npos) << errs[0];
  EXPECT_TRUE(link.open());
  EXPECT_EQ(handled.load(), 2);
  EXPECT_EQ(link.malformedLines(), 2);
}

TEST(RigBadLines, TheVirtualRigAnswersEachAndKeepsServing) {
  const Scene scene = libraryScene("open-table");
  auto rig = startRig(scene, "l-translate", 1, 50);
  auto [host, port] = parseHostPort(rig->address());
  std::string err;
  LineSocket raw = connectTcp(host, port, 1000, &err);
  ASSERT_TRUE(raw.valid()) << err;
  RigHello hello;
  hello.name = "test";
  hello.role = "client";
  ASSERT_TRUE(raw.sendLine(encodeRigLine(hello), 500));
  const auto lines = badLines();
  for (const BadLine& b : lines) ASSERT_TRUE(raw.sendLine(b.line, 1000)) << b.name;
  const auto errs = errorsFor(raw, lines.size());
  ASSERT_EQ(errs.size(), lines.size());
  for (size_t i = 0; i < lines.size(); ++i)
    EXPECT_NE(errs[i].find(lines[i].reason), std::string::npos) << lines[i].name << ": " << errs[i];
  // Still serving: a status answers a status request, and the arm has not moved.
  ASSERT_TRUE(raw.sendLine(encodeRigLine(RigStatusRequest{}), 500));
  bool status = false;
  std::string line;
  for (int i = 0; i < 100 && !status; ++i)
    if (raw.readLine(line, 20) == ReadResult::Line) status = std::holds_alternative<RigStatus>(parseRigLine(line));
  EXPECT_TRUE(status);
  EXPECT_EQ(rig->trajectoriesAccepted(), 0);
}

TEST(RigBadLines, TheEngineSideAnswersEachAndStaysUp) {
  TcpListener fake("127.0.0.1", 0);
  RigClient client("127.0.0.1", fake.port());
  std::optional<std::string> connected;
  std::thread t([&] { connected = client.connect(2000); });
  LineSocket rig = fake.accept(2000);
  ASSERT_TRUE(rig.valid());
  RigHello h;
  h.name = "fake";
  h.role = "rig";
  h.rate_hz = 35;
  ASSERT_TRUE(rig.sendLine(encodeRigLine(h), 500));
  RigStatus st;
  ASSERT_TRUE(rig.sendLine(encodeRigLine(st), 500));
  t.join();
  ASSERT_FALSE(connected) << *connected;
  const auto lines = badLines();
  for (const BadLine& b : lines) ASSERT_TRUE(rig.sendLine(b.line, 1000)) << b.name;
  const auto errs = errorsFor(rig, lines.size());
  ASSERT_EQ(errs.size(), lines.size());
  for (size_t i = 0; i < lines.size(); ++i)
    EXPECT_NE(errs[i].find(lines[i].reason), std::string::npos) << lines[i].name << ": " << errs[i];
  EXPECT_TRUE(client.up()) << client.downReason();
  // And it still hears the rig: a fault line arrives.
  ASSERT_TRUE(rig.sendLine(encodeRigLine(RigFault{"test", "after the bad lines", 1}), 500));
  EXPECT_TRUE(eventually([&] { return !client.takeFaults().empty(); }, 2000));
}
