// The numbers both clients show: no "-0°", no "360°", plurals, no heartbeat sentinel.
#include "core/view/format.h"

#include <gtest/gtest.h>

namespace lcnp {
namespace {

TEST(Format, AnglesFoldIntoZeroTo360WithoutMinusZero) {
  EXPECT_EQ(degText(-0.01), "0.0°");
  EXPECT_EQ(degText(359.97), "0.0°");
  EXPECT_EQ(degText(360.0, 0), "0°");
  EXPECT_EQ(degText(-90), "270.0°");
  EXPECT_EQ(degText(45.25, 2), "45.25°");
  EXPECT_EQ(degDeltaText(-0.04), "0.0°");
  EXPECT_EQ(degDeltaText(-12.5), "-12.5°");
  EXPECT_EQ(degDeltaText(190), "-170.0°");
}

TEST(Format, CountsHaveTheRightPlural) {
  EXPECT_EQ(countText(1, "reversal"), "1 reversal");
  EXPECT_EQ(countText(0, "reversal"), "0 reversals");
  EXPECT_EQ(countText(3, "push", "pushes"), "3 pushes");
}

TEST(Format, AHeartbeatNeverSeenIsNoneYet) {
  EXPECT_EQ(agoText(1e9), "none yet");
  EXPECT_EQ(agoText(-1), "none yet");
  EXPECT_EQ(agoText(12.4), "12 ms");
}

} // namespace
} // namespace lcnp
