// The car domain through the Session (§4.3): the same facade the CLI, the studio and the web drive.
#include "core/session/session.h"
#include "core/util/error.h"

#include <gtest/gtest.h>

using namespace lcnp;

TEST(SessionCar, LoadingACarSceneByNameTurnsTheSessionToTheCarDomain) {
  Session s;
  s.loadScene("open-table");
  EXPECT_EQ(s.snapshot()->domain, SessionDomain::Push);
  s.loadScene("parallel-park");  // not an environment: found in assets/car/
  auto snap = s.snapshot();
  EXPECT_EQ(snap->domain, SessionDomain::Car);
  ASSERT_TRUE(snap->car_scene);
  EXPECT_EQ(snap->car_scene->name, "parallel-park");
  EXPECT_FALSE(snap->scene);
  EXPECT_FALSE(snap->car_run);
  // the pushing calls say what is wrong instead of working on a stale scene
  try {
    s.plan();
    FAIL() << "plan() in the car domain must be an input error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("car scene"), std::string::npos) << e.what();
  }
  // and a pushing scene turns it back
  s.loadScene("open-table");
  EXPECT_EQ(s.snapshot()->domain, SessionDomain::Push);
  EXPECT_FALSE(s.snapshot()->car_scene);
}

TEST(SessionCar, RunCarPlansAndTracksWithTheSessionParameters) {
  Session s;
  s.loadCarScene("parallel-park");
  s.setParams({{"car_rmax", 3}, {"car_noise", true}, {"seed", 3}});
  CarRunResult r = s.runCar();
  EXPECT_TRUE(r.plan.found) << r.reason;
  EXPECT_TRUE(r.success) << r.reason;
  EXPECT_LE(r.reversals, 3);
  auto snap = s.snapshot();
  ASSERT_TRUE(snap->car_run);
  EXPECT_EQ(snap->status, SessionStatus::Succeeded);
  EXPECT_DOUBLE_EQ(snap->car_run->path_length, r.path_length);
  // R_max = 0 cannot park: the session reports the planner's reason
  s.setParam("car_rmax", 0);
  CarRunResult r0 = s.runCar();
  EXPECT_FALSE(r0.plan.found);
  EXPECT_EQ(s.snapshot()->status, SessionStatus::Failed);
  EXPECT_NE(s.snapshot()->message.find("R_max = 0"), std::string::npos) << s.snapshot()->message;
}

TEST(SessionCar, CommandsLoadRunAndSnapshotAsJson) {
  Session s;
  nlohmann::json r = s.execute({{"cmd", "load"}, {"path", "corner"}});
  EXPECT_EQ(r["domain"], "car");
  r = s.execute({{"cmd", "car_run"}, {"paths", true}});
  EXPECT_TRUE(r["ok"].get<bool>());
  EXPECT_TRUE(r["found"].get<bool>());
  EXPECT_GT(r["path"].size(), 2u);
  nlohmann::json j = s.execute({{"cmd", "snapshot"}});
  EXPECT_EQ(j["domain"], "car");
  EXPECT_EQ(j["car_scene"]["name"], "corner");
  EXPECT_GT(j["car_run"]["path_length"].get<double>(), 0);
  EXPECT_GT(j["car_run"]["tracked"].size(), j["car_run"]["track"]["steps"].get<size_t>())
      << "the tracked run: the start and a pose after every executed action";
  // a posted car scene object is told apart by its format
  nlohmann::json scene = j["car_scene"];
  scene["name"] = "posted-corner";
  r = s.execute({{"cmd", "load"}, {"scene", scene}});
  EXPECT_EQ(r["scene"], "posted-corner");
  // bad input names the JSON path
  nlohmann::json bad = scene;
  bad["car"]["wheelbase"] = -1;
  EXPECT_THROW(s.execute({{"cmd", "load"}, {"scene", bad}}), InputError);
  EXPECT_EQ(s.snapshot()->car_scene->name, "posted-corner") << "a bad scene leaves the session as it was";
  EXPECT_THROW(s.execute({{"cmd", "load_car"}, {"path", "no-such-car-scene"}}), InputError);
}

TEST(SessionCar, CarParametersAreDeclaredWithTheRest) {
  for (const char* n : {"car_rmax", "car_kmax", "car_noise", "car_track_steps"}) {
    const ParamSpec* p = findParam(n);
    ASSERT_NE(p, nullptr) << n;
    EXPECT_EQ(p->group, "car");
  }
  Params p;
  p.set("car_rmax", 1);
  p.set("car_noise", false);
  CarOptions o = carOptionsOf(p);
  EXPECT_EQ(o.rmax, 1);
  EXPECT_EQ(o.noise.steer, 0.0);
  EXPECT_THROW(p.set("car_kmax", 9), InputError);
}
