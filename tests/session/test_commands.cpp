// The Session's command table (core/session/command.h): each command declared once, looked up by
// execute / submit, with the argument, domain and busy guards run from the declaration.
#include "core/session/session.h"
#include "tests/session/session_test_util.h"
#include "core/geom/polygon.h"
#include "core/plan/planner.h"
#include "core/util/error.h"

#include <gtest/gtest.h>

#include <chrono>
#include <set>
#include <thread>

using namespace lcnp;
using nlohmann::json;

namespace {
using sessiontest::kQuick;
using sessiontest::waitFor;
} // namespace

TEST(Commands, DescribeListsEveryCommandOnceWithItsDeclaration) {
  Session s;
  const json d = s.execute({{"cmd", "describe"}});
  ASSERT_TRUE(d["commands"].is_array());
  std::set<std::string> names;
  for (const json& c : d["commands"]) {
    EXPECT_TRUE(names.insert(c["name"].get<std::string>()).second) << "twice: " << c["name"];
    EXPECT_FALSE(c["help"].get<std::string>().empty()) << c["name"];
    EXPECT_TRUE(c["domain"] == "push" || c["domain"] == "car" || c["domain"] == "point" || c["domain"] == "any") << c.dump();
    EXPECT_TRUE(c["lane"] == "immediate" || c["lane"] == "queued" || c["lane"] == "long") << c.dump();
  }
  EXPECT_EQ(names.size(), commandSpecs().size());
  for (const char* n : {"load", "plan", "step", "run", "car_run", "next_segment", "slice", "facets", "describe"})
    EXPECT_TRUE(names.count(n)) << n;
  const CommandSpec* step = findCommand("step");
  ASSERT_NE(step, nullptr);
  EXPECT_EQ(step->domain, CommandDomain::Push);
  EXPECT_EQ(step->lane, CommandLane::Long);
  EXPECT_EQ(findCommand("no_such"), nullptr);
}

TEST(Commands, ArgumentsAreCheckedAgainstTheSchema) {
  Session s;
  s.execute({{"cmd", "load"}, {"path", "gap"}});
  auto pathOf = [&](const json& c) {
    try {
      s.execute(c);
    } catch (const InputError& e) {
      return e.json_path;
    }
    return std::string("accepted");
  };
  EXPECT_EQ(pathOf({{"cmd", "set_start"}, {"x", "a"}, {"y", 0}}), "/x");
  EXPECT_EQ(pathOf({{"cmd", "set_start"}, {"x", 0.1}}), "/y");  // required
  EXPECT_EQ(pathOf({{"cmd", "step"}, {"n", 0}}), "/n");         // below its range
  EXPECT_EQ(pathOf({{"cmd", "plan"}, {"colour", "red"}}), "/colour");  // unknown key
  EXPECT_EQ(pathOf({{"cmd", "set_params"}, {"values", {{"k", -3}}}}), "/k");  // checked as parameters
  EXPECT_EQ(pathOf({{"cmd", 7}}), "/cmd");
  EXPECT_EQ(pathOf({{"cmd", "fly"}}), "/cmd");
  EXPECT_EQ(pathOf({{"cmd", "pause"}, {"async", true}}), "accepted");
}

TEST(Commands, TheDomainGuardThrowsDomainError) {
  Session s;
  s.execute({{"cmd", "load"}, {"path", "corner"}});  // a car scene
  EXPECT_EQ(s.snapshot()->domain, SessionDomain::Car);
  for (const char* c : {"plan", "step", "build_cspace", "set_goal", "slice", "next_segment", "facets"}) {
    json cmd = {{"cmd", c}};
    if (std::string(c) == "set_goal" || std::string(c) == "next_segment") cmd.update({{"x", 1}, {"y", 1}});
    EXPECT_THROW(s.execute(cmd), DomainError) << c;
  }
  EXPECT_THROW(s.submit({{"cmd", "run"}}), DomainError);
  Session p;
  p.execute({{"cmd", "load"}, {"path", "gap"}});
  EXPECT_THROW(p.execute({{"cmd", "car_run"}}), DomainError);
}

TEST(Commands, LongWorkRefusesQueuedCommandsButNotImmediateOnes) {
  Session s;
  s.execute({{"cmd", "load"}, {"path", "clutter"}});
  s.setParams({{"grid_nx", 256}, {"grid_ny", 256}, {"grid_nt", 120}});  // a build that takes a while
  EXPECT_EQ(s.submit({{"cmd", "build_cspace"}}), (json{{"ok", true}, {"queued", true}}));
  ASSERT_TRUE(waitFor([&] { return isWorking(s.snapshot()->status); }, 5000)) << s.snapshot()->status;
  if (s.snapshot()->status == SessionStatus::Building) {
    EXPECT_THROW(s.execute({{"cmd", "plan"}}), BusyError);
    EXPECT_THROW(s.execute({{"cmd", "set_param"}, {"name", "k"}, {"value", 3}}), BusyError);
    EXPECT_THROW(s.submit({{"cmd", "run"}}), BusyError);
    EXPECT_EQ(s.execute({{"cmd", "params"}})["ok"], true);  // immediate: reads the latest snapshot
  }
  EXPECT_EQ(s.execute({{"cmd", "cancel"}})["ok"], true);
  s.waitIdle();
  EXPECT_FALSE(isWorking(s.snapshot()->status));
}

TEST(Commands, QueriesAnswerPlainDataOrNotReady) {
  Session s;
  s.execute({{"cmd", "load"}, {"path", "gap"}});
  s.setParams(kQuick);
  EXPECT_THROW(s.execute({{"cmd", "next_segment"}, {"x", 0.1}, {"y", 0.1}}), NotReadyError);
  EXPECT_THROW(s.execute({{"cmd", "slice"}}), NotReadyError);
  const json p = s.execute({{"cmd", "plan"}});
  ASSERT_TRUE(p["found"].get<bool>()) << p.dump();
  const json png = s.execute({{"cmd", "slice"}, {"theta_deg", 30}});
  ASSERT_TRUE(png["png"].is_binary());
  EXPECT_GT(png["png"].get_binary().size(), 1000u);
  EXPECT_EQ(s.execute({{"cmd", "slice"}, {"format", "json"}})["nx"], 64);
  // next_segment from the start pose: on the path, its first segment
  const Pose2 start = s.snapshot()->task.start;
  const json n = s.execute({{"cmd", "next_segment"}, {"x", start.x}, {"y", start.y}, {"theta_deg", radToDeg(start.theta)}});
  EXPECT_EQ(n["path_cell"], 0);
  EXPECT_EQ(n["on_path"], true);
  EXPECT_EQ(n["segment"], 0);
  const json f = s.execute({{"cmd", "facets"}});
  EXPECT_GT(f["triangle_count"].get<size_t>(), 0u);
  EXPECT_EQ(f["triangles"].size(), f["triangle_count"].get<size_t>());
  EXPECT_GT(f["facet_count"].get<size_t>(), 0u);
  // the snapshot carries the mesh the command made (the studio's 3-D view reads it there)
  ASSERT_TRUE(s.snapshot()->facets);
  EXPECT_EQ(s.snapshot()->facets->triangles.size(), f["triangle_count"].get<size_t>());
  const json brief = s.execute({{"cmd", "facets"}, {"mesh", false}});
  EXPECT_FALSE(brief.contains("vertices"));
  EXPECT_EQ(brief["facet_count"], f["facet_count"]);
  EXPECT_EQ(s.execute({{"cmd", "drawing"}})["domain"], "push");
}

TEST(Commands, ArmPreviewPlansThePushOnThePuma) {
  Session s;
  s.execute({{"cmd", "load"}, {"path", "open-table"}});
  s.setParams(kQuick);
  EXPECT_THROW(s.execute({{"cmd", "arm_preview"}}), NotReadyError);  // no run, no push given
  EXPECT_THROW(s.execute({{"cmd", "arm_preview"}, {"start_x", 0.1}}), InputError);  // a push is all four or none
  const Pose2 start = s.snapshot()->task.start;
  // a short push at the object's start pose, from 5 cm beside it
  const json near = {{"cmd", "arm_preview"}, {"start_x", start.x - 0.05}, {"start_y", start.y}, {"dx", 0.02}, {"dy", 0.0}};
  const json p = s.execute(near);
  EXPECT_EQ(p["kind"], "preview");
  ASSERT_TRUE(p["ok"].get<bool>()) << p.dump();
  EXPECT_EQ(p["arm"]["waypoints"].size(), 4u);
  EXPECT_EQ(p["arm"]["joints"].size(), 6u);
  EXPECT_GT(p["arm"]["frames"].size(), 1u);
  EXPECT_GT(p["duration_s"].get<double>(), 0.0);
  // the same push far off the table is refused with a reason
  json far = near;
  far["start_x"] = 5.0;
  const json q = s.execute(far);
  EXPECT_FALSE(q["ok"].get<bool>());
  EXPECT_FALSE(q["reason"].get<std::string>().empty());
  // after a step, the run's last push at its sensed pose is the default
  s.step();
  auto snap = s.snapshot();
  ASSERT_TRUE(snap->push);
  const json d = s.execute({{"cmd", "arm_preview"}});
  const json e = s.execute({{"cmd", "arm_preview"}, {"start_x", snap->push->start.x}, {"start_y", snap->push->start.y},
                            {"dx", snap->push->delta.x}, {"dy", snap->push->delta.y}, {"x", snap->sensed.x},
                            {"y", snap->sensed.y}, {"theta_deg", radToDeg(snap->sensed.theta)}});
  EXPECT_EQ(d, e);
}

// Issue #17: a goal inside an obstacle is reported by pose_check with the planner's snapped pose,
// and plan / step / run are refused (naming the pose and the obstacle) until accept_snap or a move.
TEST(Commands, AGoalInsideAnObstacleRefusesTheRunUntilTheSnapIsAccepted) {
  Session s;
  s.execute({{"cmd", "load"}, {"path", "peg-in-hole"}});
  s.execute({{"cmd", "set_params"}, {"values", kQuick}});
  const Scene& sc = *s.snapshot()->scene;
  const Obstacle* middle = nullptr;
  for (const Obstacle& o : sc.obstacles)
    if (o.id == "block-middle") middle = &o;
  ASSERT_NE(middle, nullptr);
  const Vec2 inside = areaCentroid(middle->polygon);
  EXPECT_FALSE(s.execute({{"cmd", "pose_check"}})["blocked"]) << "the library's task is free";
  s.execute({{"cmd", "set_goal"}, {"x", inside.x}, {"y", inside.y}, {"theta_deg", 0}});

  json c = s.execute({{"cmd", "pose_check"}});
  EXPECT_TRUE(c["blocked"]);
  EXPECT_TRUE(c["poses"][0]["free"]) << c.dump();
  const json goal = c["poses"][1];
  EXPECT_EQ(goal["which"], "goal");
  EXPECT_FALSE(goal["free"]);
  EXPECT_EQ(goal["obstacles"], json::array({"block-middle"}));
  EXPECT_TRUE(goal["snapped"].is_null()) << "no C-space yet, no snap";

  for (const char* what : {"step", "plan", "run"}) {
    try {
      s.execute({{"cmd", what}});
      ADD_FAILURE() << what << " was not refused";
    } catch (const BlockedPoseError& e) {
      EXPECT_EQ(e.json_path, "/task/goal");
      EXPECT_NE(e.reason.find(std::string(what) + " refused: the goal pose"), std::string::npos) << e.reason;
      EXPECT_NE(e.reason.find("block-middle"), std::string::npos) << e.reason;
    }
  }
  EXPECT_FALSE(s.snapshot()->has_run);

  s.execute({{"cmd", "build_cspace"}});
  c = s.execute({{"cmd", "pose_check"}});
  const json snapped = c["poses"][1]["snapped"];
  ASSERT_TRUE(snapped.is_object()) << c.dump();
  // the planner's own snap: planPath ends its search at the same cell
  auto snap = s.snapshot();
  const PlannedPath p = planPath(*snap->occupancy, snap->task.start, snap->task.goal);
  ASSERT_TRUE(p.goal_snapped);
  const Pose2 centre = snap->occupancy->spec.cellCentre(p.goal_cell);
  EXPECT_DOUBLE_EQ(snapped["x"].get<double>(), centre.x);
  EXPECT_DOUBLE_EQ(snapped["y"].get<double>(), centre.y);
  try {
    s.execute({{"cmd", "step"}});
    ADD_FAILURE() << "step was not refused";
  } catch (const BlockedPoseError& e) {
    EXPECT_NE(e.reason.find("snap it to"), std::string::npos) << e.reason;
    EXPECT_NE(e.reason.find("accept_snap"), std::string::npos) << e.reason;
  }

  const json a = s.execute({{"cmd", "accept_snap"}});
  ASSERT_EQ(a["moved"].size(), 1u) << a.dump();
  EXPECT_EQ(a["moved"][0]["which"], "goal");
  EXPECT_DOUBLE_EQ(s.snapshot()->task.goal.x, centre.x);
  EXPECT_DOUBLE_EQ(s.snapshot()->task.goal.y, centre.y);
  EXPECT_FALSE(s.execute({{"cmd", "pose_check"}})["blocked"]);
  const json st = s.execute({{"cmd", "step"}});
  EXPECT_EQ(st["steps"], 1);
  EXPECT_TRUE(s.snapshot()->has_run);

  // moving the goal into the block again undoes the acceptance
  s.execute({{"cmd", "set_goal"}, {"x", inside.x}, {"y", inside.y}, {"theta_deg", 0}});
  EXPECT_TRUE(s.execute({{"cmd", "pose_check"}})["blocked"]);
  EXPECT_THROW(s.execute({{"cmd", "step"}}), BlockedPoseError);
}
