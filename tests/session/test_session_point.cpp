// The point robot (§1.2) through the Session: a domain beside pushing and the car, loaded by
// "point:NAME", run by point_run, drawn from the drawing command's point_drawing.
#include "core/session/session.h"
#include "core/util/error.h"

#include <gtest/gtest.h>

using namespace lcnp;
using nlohmann::json;

TEST(SessionPoint, LoadingAPointSceneTurnsTheSessionToThePointDomain) {
  Session s;
  s.loadScene("open-table");
  EXPECT_EQ(s.snapshot()->domain, SessionDomain::Push);
  const json a = s.execute({{"cmd", "load"}, {"path", "point:fig1-4b"}});
  EXPECT_EQ(a["domain"], "point");
  auto snap = s.snapshot();
  EXPECT_EQ(snap->domain, SessionDomain::Point);
  ASSERT_TRUE(snap->point_scene);
  EXPECT_EQ(snap->point_scene_name, "fig1-4b");
  EXPECT_GT(snap->point_scene->step_height, 0);
  EXPECT_FALSE(snap->scene);
  EXPECT_FALSE(snap->point_runs);
  EXPECT_EQ(toJson(*snap)["domain"], "point");
  EXPECT_EQ(toJson(*snap)["point"]["name"], "fig1-4b");
  // the pushing and car commands say what is wrong
  EXPECT_THROW(s.execute({{"cmd", "plan"}}), DomainError);
  EXPECT_THROW(s.execute({{"cmd", "car_run"}}), DomainError);
  try {
    s.plan();
    FAIL() << "plan() in the point domain must be an input error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("point"), std::string::npos) << e.what();
  }
  // an unknown point scene names the known ones
  try {
    s.execute({{"cmd", "load"}, {"path", "point:fig9"}});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(e.reason.find("fig1-3"), std::string::npos) << e.reason;
  }
  EXPECT_EQ(s.snapshot()->point_scene_name, "fig1-4b") << "a refused load leaves the scene";
  // a pushing scene turns it back, and point_run is then refused
  s.loadScene("open-table");
  EXPECT_EQ(s.snapshot()->domain, SessionDomain::Push);
  EXPECT_FALSE(s.snapshot()->point_scene);
  EXPECT_THROW(s.execute({{"cmd", "point_run"}}), DomainError);
}

TEST(SessionPoint, PointRunRunsTheThreeMethodsAndTheDrawingShowsThem) {
  Session s;
  s.loadScene("point:fig1-3");
  const json r = s.execute({{"cmd", "point_run"}, {"seed", 4}, {"trails", true}});
  EXPECT_EQ(r["seed"], 4);
  for (const char* m : {"lcnp", "plain_map", "behaviours"}) {
    ASSERT_TRUE(r.contains(m)) << m;
    EXPECT_EQ(r[m]["trail"].size(), r[m]["steps"].get<size_t>() + 1) << m;
  }
  EXPECT_TRUE(r["lcnp"]["success"].get<bool>()) << r["lcnp"].dump();
  // the same seed again: the same runs (the seed parameter is not consumed)
  const json again = s.execute({{"cmd", "point_run"}, {"seed", 4}, {"trails", true}});
  EXPECT_EQ(again["lcnp"]["trail"], r["lcnp"]["trail"]);
  auto snap = s.snapshot();
  ASSERT_TRUE(snap->point_runs);
  EXPECT_EQ(snap->point_runs->size(), 3u);
  EXPECT_EQ(snap->status, SessionStatus::Succeeded);
  // the drawing: the obstacle outline, the nominal path, one trace per method with its contexts
  const json d = s.execute({{"cmd", "drawing"}});
  EXPECT_EQ(d["domain"], "point");
  const json& pd = d["point_drawing"];
  EXPECT_EQ(pd["scene"], "fig1-3");
  EXPECT_EQ(pd["outline"].size(), 8u);
  EXPECT_EQ(pd["nominal"].size(), 3u);
  ASSERT_EQ(pd["traces"].size(), 3u);
  EXPECT_EQ(pd["traces"][0]["method"], "lcnp");
  EXPECT_EQ(pd["traces"][0]["points"], r["lcnp"]["trail"]);
  EXPECT_EQ(pd["traces"][0]["contexts"].size(), pd["traces"][0]["points"].size() - 1);
  for (int c : pd["traces"][1]["contexts"]) EXPECT_EQ(c, -1) << "the plain map reads no context";
  EXPECT_EQ(pd["context_walls"]["8"], json::array({json::array({0, -1})})) << "−y: the floor below";
  // reset forgets the runs, keeps the scene
  s.reset();
  EXPECT_FALSE(s.snapshot()->point_runs);
  EXPECT_TRUE(s.snapshot()->point_scene);
  EXPECT_EQ(s.execute({{"cmd", "drawing"}})["point_drawing"]["traces"].size(), 0u);
  // bad arguments: JSON path and reason
  try {
    s.execute({{"cmd", "point_run"}, {"budget", 0}});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.json_path, "/budget");
  }
}

TEST(SessionPoint, OnFig1_4bTheBehavioursClimbTheStep) {
  Session s;
  s.loadPointScene("point:fig1-4b");
  const auto runs = s.runPoint(2, 60);
  ASSERT_EQ(runs.size(), 3u);
  EXPECT_EQ(runs[2].first, PointMethod::Behaviours);
  EXPECT_TRUE(runs[2].second.success) << runs[2].second.failure;
  EXPECT_GE(runs[2].second.up_and_right, 1);
}
