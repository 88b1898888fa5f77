// The rig faults of docs/reliability.md, one trial of each kind (bench_faults runs ten): the run
// stops with the reason or carries on, the arm is at rest and the message says so, no push follows
// stale sensing, the next run reconnects. And a HardwareWorld reconnects by itself when a restarted
// rig is back, with the rig's clock and frame counter started afresh.
#include "bench/fault_trials.h"
#include "rig_test_util.h"

#include <gtest/gtest.h>

using namespace lcnp;
using namespace lcnp::test;
using nlohmann::json;

namespace {

struct Shared {
  Session s;
  Shared() { faults::prepareSession(s); }
};
Shared& shared() {
  static Shared x;
  return x;
}

} // namespace

class RigFaultKind : public ::testing::TestWithParam<faults::FaultKind> {};

TEST_P(RigFaultKind, OneTrialGoesAsExpected) {
  const faults::FaultKind& k = GetParam();
  faults::TrialResult r = faults::runTrial(k, 1, shared().s);
  EXPECT_EQ(r.stopped, k.stops) << r.reason;
  EXPECT_TRUE(r.reason_ok) << "expected '" << k.reason << "' in: " << r.reason;
  EXPECT_TRUE(r.arm_stopped) << r.reason;
  if (k.stale) EXPECT_EQ(r.stale_pushes, 0);
  if (k.link_drops) EXPECT_EQ(r.reconnected, 1);
  if (k.faults.garbage_after_pushes >= 0) EXPECT_GE(r.lines_refused, faults::kGarbageLines) << "the garbage came";
  EXPECT_LT(r.seconds, 60);
}

INSTANTIATE_TEST_SUITE_P(Kinds, RigFaultKind, ::testing::ValuesIn(faults::faultKinds()),
                         [](const ::testing::TestParamInfo<faults::FaultKind>& i) {
                           std::string n;
                           for (char c : i.param.name) n += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
                           return n;
                         });

TEST(RigFaultModes, ParseAndRefuseBadSpecs) {
  RigFaults f;
  parseRigFault("garbage-after-pushes=3", f);
  parseRigFault("oversized-line-after-pushes=4", f);
  parseRigFault("restart-after-pushes=5", f);
  parseRigFault("restart-ms=250", f);
  EXPECT_EQ(f.garbage_after_pushes, 3);
  EXPECT_EQ(f.oversized_after_pushes, 4);
  EXPECT_EQ(f.restart_after_pushes, 5);
  EXPECT_EQ(f.restart_ms, 250);
  EXPECT_THROW(parseRigFault("restart-ms=600000", f), InputError);
  EXPECT_THROW(parseRigFault("restart-after-pushes=-1", f), InputError);
}

// The same World, no new run: after the rig restarts, the next sense() reconnects and trusts the
// restarted rig's frames, though their stamps (its clock started again) lie before the end of the
// last push on the old clock, which the staleness check would otherwise refuse.
TEST(RigRestart, TheWorldReconnectsAndTrustsTheRestartedRigsFrames) {
  const Scene scene = libraryScene("open-table");
  RigFaults f;
  f.restart_after_pushes = 1;
  f.restart_ms = 100;
  auto rig = startRig(scene, "l-translate", 1, 10, f);  // slow enough that the new clock stays below the old
  HardwareWorldConfig cfg = worldConfig(*rig);
  HardwareWorld w(scene, "L", scene.findTask("l-translate")->start, cfg);
  auto pushFrom = [&](const Pose2& p) {
    const Box2 b = bounds(transformed(scene.findObject("L")->polygon, p));
    return PushAction{{b.xmin - 0.01, p.y}, {0.03, 0.0}};  // 1 cm left of the object, 3 cm long
  };
  const Pose2 p0 = w.sense();
  ASSERT_TRUE(w.checkPush(pushFrom(p0)).ok) << w.checkPush(pushFrom(p0)).reason;
  const PushResult first = w.act(pushFrom(p0));
  const double old_clock = rig->rigTime();  // past the end of the first push
  const Pose2 p1 = w.sense();
  EXPECT_NEAR(p1.x, first.after.x, 1e-9);
  try {
    w.act(pushFrom(p1));
    ADD_FAILURE() << "the push finished though the rig restarted in its middle";
  } catch (const WorldFault& e) {
    EXPECT_TRUE(contains(e.what(), "rig link lost")) << e.what();
    EXPECT_TRUE(contains(e.what(), "the rig stops the arm")) << e.what();
  }
  ASSERT_TRUE(eventually([&] { return rig->restarts() == 1; }, 3000));
  EXPECT_FALSE(rig->moving()) << "the arm holds where the restart caught it";
  ASSERT_NO_THROW(w.sense());  // reconnects, retrying while the port is closed
  EXPECT_EQ(rig->connections(), 2);
  const json st = w.status();
  EXPECT_LT(st["camera"]["last_stamp_s"].get<double>(), old_clock) << "the new clock restarted below the old";
  EXPECT_FALSE(st["camera"]["stale"].get<bool>());
  EXPECT_EQ(st["link"], "up");
  bool noted = false;
  for (const auto& x : st["faults"]) noted |= contains(x.get<std::string>(), "reconnected");
  EXPECT_TRUE(noted) << st.dump();
  // and it pushes again: the restarted rig is not e-stopped, its command counter starts afresh
  const Pose2 p2 = w.sense();
  EXPECT_NO_THROW(w.act(pushFrom(p2)));
}
