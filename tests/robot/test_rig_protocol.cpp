// The rig protocol's messages survive a JSON line round trip, and malformed lines are InputError.
#include "core/robot/rig_link.h"
#include "core/robot/rig_protocol.h"
#include "core/robot/virtual_rig.h"
#include "core/util/error.h"

#include <gtest/gtest.h>

using namespace lcnp;

namespace {

template <class T> T roundTrip(const T& m) {
  const std::string line = encodeRigLine(m);
  EXPECT_EQ(line.find('\n'), std::string::npos) << "one message, one line";
  RigMessage back = parseRigLine(line);
  EXPECT_TRUE(std::holds_alternative<T>(back)) << line;
  return std::get<T>(back);
}

Joints someJoints(double k) {
  Joints q;
  q << 0.1 * k, -0.2, 0.3, -0.4, 0.5, -0.6 * k;
  return q;
}

std::string reasonOf(const std::string& line) {
  try {
    parseRigLine(line);
  } catch (const InputError& e) {
    return e.json_path + ": " + e.reason;
  }
  return "";
}

} // namespace

TEST(RigProtocol, EveryMessageRoundTrips) {
  RigHello h;
  h.name = "lcnp-rig";
  h.role = "rig";
  h.rate_hz = 35;
  h.time_scale = 20;
  h.t = 1.5;
  h.joints = someJoints(1);
  RigHello h2 = roundTrip(h);
  EXPECT_EQ(h2.name, "lcnp-rig");
  EXPECT_EQ(h2.protocol, kRigProtocolVersion);
  EXPECT_DOUBLE_EQ(h2.time_scale, 20);
  ASSERT_TRUE(h2.joints);
  EXPECT_TRUE(h2.joints->isApprox(someJoints(1)));

  JointTrajectory tr = planThrough({someJoints(1), someJoints(2), someJoints(3)}, Interpolation::QLQ, pumaDefaultRates());
  RigTrajectory t2 = roundTrip(RigTrajectory{42, tr});
  EXPECT_EQ(t2.id, 42);
  ASSERT_EQ(t2.trajectory.segments.size(), 2u);
  EXPECT_NEAR(t2.trajectory.duration(), tr.duration(), 1e-12);
  for (double t : {0.0, 0.3, 0.9 * tr.duration()})
    EXPECT_TRUE(t2.trajectory.sample(t).q.isApprox(tr.sample(t).q, 1e-12)) << t;

  RigJointCommand jc{7, someJoints(2), Interpolation::Quintic, 0.5};
  RigJointCommand jc2 = roundTrip(jc);
  EXPECT_EQ(jc2.interp, Interpolation::Quintic);
  EXPECT_DOUBLE_EQ(jc2.speed, 0.5);

  EXPECT_EQ(roundTrip(RigAck{3, 2.5}).duration, 2.5);
  EXPECT_EQ(roundTrip(RigReject{3, "no"}).reason, "no");
  RigDone d = roundTrip(RigDone{3, 9.25, true});
  EXPECT_TRUE(d.aborted);
  EXPECT_DOUBLE_EQ(d.t, 9.25);

  RigStatus s;
  s.t = 3;
  s.joints = someJoints(3);
  s.moving = true;
  s.queue = 2;
  s.active_id = 5;
  s.progress = 0.25;
  s.faults = {"link lost: x"};
  s.frames = 11;
  RigStatus s2 = roundTrip(s);
  EXPECT_TRUE(s2.moving);
  EXPECT_EQ(s2.queue, 2);
  EXPECT_EQ(s2.active_id, 5);
  EXPECT_EQ(s2.faults, s.faults);
  EXPECT_EQ(s2.frames, 11);

  RigFrame f;
  f.id = 9;
  f.index = 4;
  f.stamp_s = 1.25;
  f.t = 1.5;
  f.width = 2;
  f.height = 1;
  f.encoding = "gray8";
  const uint8_t px[2] = {0, 255};
  f.data = base64Encode(px, 2);
  RigFrame f2 = roundTrip(f);
  EXPECT_EQ(base64Decode(f2.data), std::vector<uint8_t>({0, 255}));
  EXPECT_DOUBLE_EQ(f2.stamp_s, 1.25);

  EXPECT_EQ(roundTrip(RigFrameRequest{4, "gray8"}).encoding, "gray8");
  roundTrip(RigStatusRequest{});
  roundTrip(RigEStop{});
  roundTrip(RigEStopRelease{});
  EXPECT_EQ(roundTrip(RigFault{"collision", "here", 2}).detail, "here");
  EXPECT_EQ(roundTrip(RigError{"bad"}).reason, "bad");
  RigSetObjectPose p = roundTrip(RigSetObjectPose{Pose2{0.1, 0.2, degToRad(30)}});
  EXPECT_NEAR(p.pose.theta, degToRad(30), 1e-12);
  EXPECT_EQ(roundTrip(RigHeartbeat{12, 0.5}).seq, 12u);
}

TEST(RigProtocol, MalformedLinesAreInputErrorsWithThePath) {
  EXPECT_NE(reasonOf("{not json").find("not JSON"), std::string::npos);
  EXPECT_NE(reasonOf("[1, 2]").find("object"), std::string::npos);
  EXPECT_EQ(reasonOf("{}"), "/type: missing");
  EXPECT_NE(reasonOf(R"({"type": "warp"})").find("unknown message type 'warp'"), std::string::npos);
  EXPECT_NE(reasonOf(R"({"type": "hello"})").find("/protocol"), std::string::npos);
  EXPECT_NE(reasonOf(R"({"type": "joint_command", "id": 1, "target": [1, 2, 3]})").find("/target: expects 6 joint"),
            std::string::npos);
  EXPECT_NE(reasonOf(R"({"type": "joint_command", "id": 1, "target": [1, 2, 3, 4, 5, "x"]})").find("/target/5"),
            std::string::npos);
  EXPECT_NE(reasonOf(R"({"type": "trajectory", "id": 1, "segments": []})").find("/segments"), std::string::npos);
  EXPECT_NE(reasonOf(R"({"type": "trajectory", "id": 1, "segments": [{"q0": [0,0,0,0,0,0], "q1": [0,0,0,0,0,0], "interp": "cubic", "T": 1}]})")
                .find("/segments/0/interp"),
            std::string::npos);
  EXPECT_NE(reasonOf(R"({"type": "trajectory", "id": 1, "segments": [{"q0": [0,0,0,0,0,0], "q1": [0,0,0,0,0,0], "interp": "qlq", "T": -1}]})")
                .find("/segments/0/T"),
            std::string::npos);
  EXPECT_NE(reasonOf(R"({"type": "trajectory", "id": 1, "segments": [{"q0": [0,0,0,0,0,0], "q1": [0,0,0,0,0,0], "interp": "qlq", "T": 1, "tb": 0.8}]})")
                .find("/segments/0/tb"),
            std::string::npos);
  EXPECT_NE(reasonOf(R"({"type": "ack", "id": 1.5})").find("/id: expects an integer"), std::string::npos);
  EXPECT_NE(reasonOf(R"({"type": "frame_request", "id": 1, "encoding": "jpeg"})").find("/encoding"), std::string::npos);
  EXPECT_NE(reasonOf(R"({"type": "frame", "id": 1, "stamp_s": 0, "width": 0, "height": 5, "encoding": "png", "data": ""})")
                .find("/width"),
            std::string::npos);
  EXPECT_NE(reasonOf(R"({"type": "sim_set_pose", "pose": {"x": 1}})").find("/pose/y"), std::string::npos);
  try {
    parseRigLine("{");
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file, "rig line");
  }
}

TEST(RigProtocol, Base64RoundTripsAndRejectsGarbage) {
  for (size_t n = 0; n < 8; ++n) {
    std::vector<uint8_t> v(n);
    for (size_t i = 0; i < n; ++i) v[i] = uint8_t(37 * i + 250);
    std::string e = base64Encode(v.data(), v.size());
    EXPECT_EQ(e.size() % 4, 0u);
    EXPECT_EQ(base64Decode(e), v) << n;
  }
  EXPECT_EQ(base64Encode(reinterpret_cast<const uint8_t*>("Man"), 3), "TWFu");
  EXPECT_EQ(base64Encode(reinterpret_cast<const uint8_t*>("Ma"), 2), "TWE=");
  EXPECT_THROW(base64Decode("TWF"), InputError);
  EXPECT_THROW(base64Decode("TW!u"), InputError);
  EXPECT_THROW(base64Decode("T=Fu"), InputError);
}

TEST(RigProtocol, AddressesAndFaultSpecs) {
  auto [h, p] = parseHostPort(rigDefaultAddress());
  EXPECT_EQ(h, "127.0.0.1");
  EXPECT_EQ(p, kRigDefaultPort);
  EXPECT_THROW(parseHostPort("127.0.0.1"), InputError);
  EXPECT_THROW(parseHostPort("host:"), InputError);
  EXPECT_THROW(parseHostPort("host:99999"), InputError);
  EXPECT_THROW(parseHostPort("host:12a"), InputError);

  RigFaults f;
  parseRigFault("drop-link-after-pushes=3", f);
  parseRigFault("delay-ms=250", f);
  parseRigFault("stale-frames-after=0", f);
  parseRigFault("reject-command=2", f);
  EXPECT_EQ(f.drop_link_after_pushes, 3);
  EXPECT_EQ(f.delay_ms, 250);
  EXPECT_EQ(f.stale_frames_after, 0);
  EXPECT_EQ(f.reject_command, 2);
  EXPECT_THROW(parseRigFault("reject-command=0", f), InputError);
  EXPECT_THROW(parseRigFault("melt=1", f), InputError);
  EXPECT_THROW(parseRigFault("delay-ms", f), InputError);
  EXPECT_THROW(parseRigFault("delay-ms=-4", f), InputError);
}
