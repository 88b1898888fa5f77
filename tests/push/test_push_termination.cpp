// Every push terminates in bounded time. Regression: at the default 0.5 mm step, push 91 of scene 78
// of the sequential random-clutter test (seed 11) crawled forever — a stick/slide flip right after
// every obstacle push-back made the event bisection shrink the step to ~1e-10 m.
#include "core/push/push.h"
#include "clutter_scenes.h"

#include <gtest/gtest.h>

#include <chrono>

using namespace lcnp;
using namespace lcnp::testing_collide;

namespace {

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

} // namespace

TEST(PushTermination, ClutterSeed11Scene78Push91Completes) {
  // Rebuild the case from the generator: the draws do not depend on the push results, so earlier
  // scenes are drawn without being pushed. The pose is where pushes 0–90 of the scene had taken the
  // object before the fix (the wall-slide response has changed that path since); at it, push 91
  // crawled at ~1e-10 m per step.
  std::mt19937_64 rng(11);
  const double step = PushParams{}.step;
  for (int scene = 0; scene < 78; ++scene) {
    ClutterScene sc = clutterScene(rng, ContactResponse::Sequential, step);
    for (int k = 0; k < 100; ++k) (void)clutterPush(rng, sc, sc.start);
  }
  ClutterScene sc = clutterScene(rng, ContactResponse::Sequential, step);
  for (int k = 0; k < 91; ++k) (void)clutterPush(rng, sc, sc.start);
  const Pose2 pose{0.1504682165767835, 0.189333295508338, 1.6856572289873786};
  const PushAction act = clutterPush(rng, sc, pose);
  const auto t0 = std::chrono::steady_clock::now();
  const PushResult r = simulatePush(sc.env, pose, act, sc.params, rng);
  const double t = seconds(t0);
  std::printf("scene 78 push 91: %.4f s, travel %.4f m of %.4f, jammed %d, stalled %d\n", t, r.pusher_travel,
              norm(act.delta), r.jammed, r.stalled);
  EXPECT_LT(t, 0.5);
  EXPECT_FALSE(r.stalled);  // it finished by the mechanics, not by the step bound
  EXPECT_TRUE(r.contact);
}

TEST(PushTermination, FirstScenesOfBothMethodsStayFast) {
  // 2,000 clutter pushes per method at the default step: none may take long or stall.
  for (ContactResponse resp : {ContactResponse::Sequential, ContactResponse::Penalty}) {
    std::mt19937_64 rng(resp == ContactResponse::Sequential ? 11 : 12);
    double worst = 0;
    for (int scene = 0; scene < 20; ++scene) {
      ClutterScene sc = clutterScene(rng, resp, PushParams{}.step);
      Pose2 pose = sc.start;
      for (int k = 0; k < 100; ++k) {
        const PushAction act = clutterPush(rng, sc, pose);
        const auto t0 = std::chrono::steady_clock::now();
        const PushResult r = simulatePush(sc.env, pose, act, sc.params, rng);
        worst = std::max(worst, seconds(t0));
        ASSERT_FALSE(r.stalled) << "scene " << scene << " push " << k;
        pose = r.after;
      }
    }
    EXPECT_LT(worst, 0.5);
  }
}
