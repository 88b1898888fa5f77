// Vision in the loop at the thesis's camera resolution (§5.4): the virtual rig's camera has 5 mm
// pixels, the engine-side calibration is that camera's, and the recognizer (its parameters derived
// from the pixel size) gives the engine every pose it acts on. The run reaches the goal; the poses
// the engine used are the recognizer's (off the rig's truth by the quantization, one recognized frame
// per reading); frames in which the object cannot be seen are counted and read again.
#include "rig_test_util.h"

#include "core/session/session.h"
#include "core/vision/calibration.h"

#include <gtest/gtest.h>

using namespace lcnp;
using namespace lcnp::test;

namespace {

constexpr double kPixelM = 0.005;

struct FiveMm {
  Scene scene = libraryScene("open-table");
  SyntheticCamera cam = pixelSizeCamera(scene.workspace, kPixelM);
  FiveMm() { scene.camera_json = calibrationToJson(cam.calib); }
  std::unique_ptr<VirtualRig> rig(uint64_t seed, RigFaults f = {}) const {
    return startRig(scene, "l-translate", seed, 2000, f, 0, &cam);
  }
  void prepare(Session& s, const VirtualRig& rig, int seed) const {
    s.setScene(scene);
    s.selectTask("l-translate");
    s.setParam("seed", seed);
    s.setParam("max_steps", 250);
    s.setParam("goal_samples", 1);  // every estimate is one reading, so each can be traced to its frame
    s.setBackend("rig", {{"address", rig.address()}});
  }
};

bool withinGoal(const Task& t, const Pose2& p) {
  return std::hypot(p.x - t.goal.x, p.y - t.goal.y) <= t.tolerance.position &&
         std::abs(wrapPi(p.theta - t.goal.theta)) <= t.tolerance.theta;
}

const VirtualRig::FrameTruth* truthOf(const std::vector<VirtualRig::FrameTruth>& ts, int64_t index) {
  for (const auto& t : ts)
    if (t.index == index) return &t;
  return nullptr;
}

} // namespace

TEST(RigVision, ATranslationWithFiveMillimetreFramesReachesTheGoalOnThePosesTheRecognizerGave) {
  FiveMm f;
  auto rig = f.rig(1);
  Session s;
  f.prepare(s, *rig, 1);
  const RunMetrics m = s.run();
  const Task& task = *f.scene.findTask("l-translate");
  EXPECT_TRUE(m.success) << m.failure;
  EXPECT_TRUE(withinGoal(task, rig->objectPose())) << "judged on the rig's truth";
  auto hw = std::dynamic_pointer_cast<HardwareWorld>(s.liveWorld());
  ASSERT_TRUE(hw);
  EXPECT_EQ(hw->recognizerParams().features.levels, 1) << "the L is 9 px in radius in these frames";
  EXPECT_EQ(rig->framesServed(), hw->recognizerFrames()) << "every frame went through the recognizer";

  // one recognized frame per reading the engine took, and the estimates it logged are those readings
  const auto readings = hw->readings();
  EXPECT_EQ(int(readings.size()), m.senses);
  EXPECT_EQ(hw->recognizerFrames(), int(readings.size()) + hw->recognizerFailures());
  const auto log = s.runLog();
  ASSERT_FALSE(log.empty());
  size_t matched = 0;
  for (const LogRecord& rec : log)
    for (const auto& r : readings)
      if (r.pose.x == rec.sensed.x && r.pose.y == rec.sensed.y && r.pose.theta == rec.sensed.theta) {
        ++matched;
        break;
      }
  EXPECT_EQ(matched, log.size()) << "every cycle acted on a pose the recognizer returned";

  // those readings are the camera's, not the simulator's: off the truth by a fraction of a pixel
  const auto truths = rig->frameTruths();
  int off = 0;
  double worst = 0, sum = 0;
  for (const auto& r : readings) {
    const auto* t = truthOf(truths, r.frame_index);
    ASSERT_NE(t, nullptr) << "frame " << r.frame_index;
    const double e = std::hypot(r.pose.x - t->pose.x, r.pose.y - t->pose.y);
    worst = std::max(worst, e);
    sum += e;
    off += e > 1e-6;
  }
  EXPECT_LE(worst, 0.5 * kPixelM + 0.0005) << "within half a pixel and half a millimetre";
  EXPECT_GE(off, int(0.9 * readings.size())) << "the truth would be exact";
  EXPECT_GT(sum / readings.size(), 1e-4) << "mean error above 0.1 mm: quantization noise, not the simulator's pose";
  std::printf("{\"rig_vision\": \"5mm\", \"pushes\": %d, \"readings\": %zu, \"mean_error_mm\": %.2f, \"worst_error_mm\": %.2f}\n",
              m.steps, readings.size(), 1000 * sum / readings.size(), 1000 * worst);
}

TEST(RigVision, FramesThatHideTheObjectAreCountedAndReadAgain) {
  FiveMm f;
  RigFaults faults;
  faults.hide_object_every = 4;  // every fourth frame shows the table without the L
  auto rig = f.rig(2, faults);
  Session s;
  f.prepare(s, *rig, 2);
  const RunMetrics m = s.run();
  EXPECT_TRUE(m.success) << m.failure;
  EXPECT_TRUE(withinGoal(*f.scene.findTask("l-translate"), rig->objectPose()));
  auto hw = std::dynamic_pointer_cast<HardwareWorld>(s.liveWorld());
  ASSERT_TRUE(hw);
  const auto truths = rig->frameTruths();
  int hidden = 0;
  for (const auto& t : truths) hidden += t.hidden;
  ASSERT_GT(hidden, 5);
  EXPECT_EQ(hw->recognizerFailures(), hidden) << "each hiding frame is one recognizer failure, and no other frame is";
  for (const auto& r : hw->readings()) EXPECT_FALSE(truthOf(truths, r.frame_index)->hidden) << "frame " << r.frame_index;
  EXPECT_EQ(int(hw->readings().size()), m.senses) << "a failed frame is read again, not given to the engine";
  EXPECT_EQ(hw->status()["camera"]["recognizer_failures"], hidden);
}

TEST(RigVision, AnObjectHiddenInEveryFrameStopsTheRunWithTheReasonAndNoPush) {
  FiveMm f;
  RigFaults faults;
  faults.hide_object_every = 1;
  auto rig = f.rig(3, faults);
  Session s;
  f.prepare(s, *rig, 3);
  const RunMetrics m = s.run();
  EXPECT_FALSE(m.success);
  EXPECT_TRUE(contains(m.failure, "does not see object 'L'")) << m.failure;
  EXPECT_EQ(m.steps, 0);
  EXPECT_EQ(rig->trajectoriesAccepted(), 0);
  auto hw = std::dynamic_pointer_cast<HardwareWorld>(s.liveWorld());
  ASSERT_TRUE(hw);
  EXPECT_EQ(hw->recognizerFailures(), HardwareWorldConfig{}.recognize_attempts);
}

TEST(RigVision, HideObjectFaultSpecParses) {
  RigFaults f;
  parseRigFault("hide-object-every=7", f);
  EXPECT_EQ(f.hide_object_every, 7);
  EXPECT_THROW(parseRigFault("hide-object-every=0", f), InputError);
}
