// The Session's scene edits (core/session/session_edit.cpp): each edit command changes the
// Session's scene (the one the studio and the browser draw), goes on a bounded undo history, and
// supersedes a C-space build instead of being refused; the rebuild waits for edits to settle.
#include "core/session/session.h"
#include "tests/session/session_test_util.h"
#include "core/cspace/cspace.h"
#include "core/geom/polygon.h"
#include "core/scene/scene_edit.h"
#include "core/scene/scene_io.h"
#include "core/util/error.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

using namespace lcnp;
using nlohmann::json;

namespace {
using sessiontest::kQuick;
using sessiontest::waitFor;

const Obstacle& obstacle(const Session& s, const std::string& id) {
  for (const Obstacle& o : s.snapshot()->scene->obstacles)
    if (o.id == id) return o;
  throw std::runtime_error("no obstacle " + id);
}

std::string pathOf(Session& s, const json& cmd) {
  try {
    s.execute(cmd);
  } catch (const InputError& e) {
    return e.json_path;
  }
  return "accepted";
}

// The C-space of the session's scene as it is now, built here from the snapshot's scene.
OccupancyGrid expectedGrid(const Session& s) {
  auto snap = s.snapshot();
  return buildOccupancy(snap->object, obstaclePolygons(snap->scene->obstacles), snap->grid);
}
} // namespace

TEST(SceneEdits, RotateObstacleTurnsAboutItsCentroidAndUndoRestoresIt) {
  Session s;
  s.execute({{"cmd", "load"}, {"path", "gap"}});
  const std::string id = s.snapshot()->scene->obstacles.back().id;
  const Polygon before = obstacle(s, id).polygon;
  s.execute({{"cmd", "rotate_obstacle"}, {"id", id}, {"deg", 90}});
  const Polygon after = obstacle(s, id).polygon;
  ASSERT_EQ(after.outer.size(), before.outer.size());
  const Vec2 c = areaCentroid(before);
  EXPECT_NEAR(norm(areaCentroid(after) - c), 0, 1e-9);
  for (size_t i = 0; i < before.outer.size(); ++i) EXPECT_NEAR(norm(after.outer[i] - (c + rotate(before.outer[i] - c, kPi / 2))), 0, 1e-9);
  EXPECT_EQ(s.snapshot()->undo_depth, 1u);
  s.execute({{"cmd", "undo"}});
  for (size_t i = 0; i < before.outer.size(); ++i) EXPECT_NEAR(norm(obstacle(s, id).polygon.outer[i] - before.outer[i]), 0, 1e-12);
  EXPECT_EQ(s.snapshot()->undo_depth, 0u);
  EXPECT_EQ(s.snapshot()->redo_depth, 1u);
  s.execute({{"cmd", "redo"}});
  EXPECT_NEAR(norm(obstacle(s, id).polygon.outer[0] - after.outer[0]), 0, 1e-12);
  EXPECT_EQ(pathOf(s, {{"cmd", "rotate_obstacle"}, {"id", "nothing-here"}, {"deg", 5}}), "/id");
  EXPECT_EQ(pathOf(s, {{"cmd", "rotate_obstacle"}, {"id", id}}), "/deg");  // required
}

TEST(SceneEdits, SetObstacleReplacesItsShapeAndDropsTheCSpace) {
  Session s;
  s.execute({{"cmd", "load"}, {"path", "gap"}});
  s.setParams(kQuick);
  s.buildCSpace();
  ASSERT_TRUE(s.snapshot()->has_cspace);
  const std::string id = s.snapshot()->scene->obstacles.back().id;
  Polygon sq;
  sq.outer = {{0.30, 0.05}, {0.34, 0.05}, {0.34, 0.09}, {0.30, 0.09}};
  const json square = {{"id", id}, {"polygon", polygonToJson(sq)}};
  s.execute({{"cmd", "set_obstacle"}, {"obstacle", square}});
  const Obstacle& o = obstacle(s, id);
  ASSERT_EQ(o.polygon.outer.size(), 4u);
  EXPECT_NEAR(areaCentroid(o.polygon).x, 0.32, 1e-12);
  EXPECT_FALSE(o.wall);
  EXPECT_FALSE(s.snapshot()->has_cspace);  // the C-space was of the old shape
  // a wall keeps its segment and gets its rectangle
  const json wall = {{"from", {0.1, 0.2}}, {"to", {0.2, 0.2}}};
  s.execute({{"cmd", "set_obstacle"}, {"obstacle", {{"id", id}, {"wall", wall}}}});
  ASSERT_TRUE(obstacle(s, id).wall);
  EXPECT_NEAR(obstacle(s, id).wall->to.x, 0.2, 1e-12);
  EXPECT_EQ(obstacle(s, id).polygon.outer.size(), 4u);
  const json elsewhere = {{"id", "nothing-here"}, {"polygon", square["polygon"]}};
  EXPECT_EQ(pathOf(s, {{"cmd", "set_obstacle"}, {"obstacle", elsewhere}}), "/id");
  // the round trip the studio makes: obstacleToJson is what set_obstacle takes
  Obstacle turned = obstacle(s, id);
  rotateObstacle(turned, 0.3);
  s.execute({{"cmd", "set_obstacle"}, {"obstacle", obstacleToJson(turned)}});
  EXPECT_NEAR(norm(obstacle(s, id).wall->from - turned.wall->from), 0, 1e-12);
  EXPECT_EQ(s.snapshot()->undo_depth, 3u);
}

TEST(SceneEdits, RemoveObjectDropsItsTasksButNeverTheLastOne) {
  Session s;
  s.execute({{"cmd", "load"}, {"path", "clutter"}});
  const size_t tasks = s.snapshot()->scene->tasks.size();
  ASSERT_GT(tasks, 1u);
  const std::string selected = s.snapshot()->task_id, object = s.snapshot()->task.object;
  const json r = s.execute({{"cmd", "remove_object"}, {"id", object}});
  auto snap = s.snapshot();
  EXPECT_FALSE(snap->scene->findObject(object));
  for (const Task& t : snap->scene->tasks) EXPECT_NE(t.object, object);
  EXPECT_LT(snap->scene->tasks.size(), tasks);
  EXPECT_NE(snap->task_id, selected);  // its task went: another is selected
  EXPECT_EQ(r["task"], snap->task_id);
  EXPECT_NE(snap->task.object, object);
  EXPECT_EQ(pathOf(s, {{"cmd", "remove_object"}, {"id", object}}), "/id");  // gone already
  // removing objects until one task is left: the last is refused, the scene unchanged
  while (s.snapshot()->scene->objects.size() > 1) {
    const std::string id = s.snapshot()->scene->objects.front().id;
    bool used = false;
    for (const Task& t : s.snapshot()->scene->tasks) used = used || t.object == id;
    const size_t left = s.snapshot()->scene->tasks.size();
    if (used && left == size_t(std::count_if(s.snapshot()->scene->tasks.begin(), s.snapshot()->scene->tasks.end(),
                                             [&](const Task& t) { return t.object == id; }))) {
      EXPECT_EQ(pathOf(s, {{"cmd", "remove_object"}, {"id", id}}), "/id");
      EXPECT_EQ(s.snapshot()->scene->tasks.size(), left);
      break;
    }
    s.execute({{"cmd", "remove_object"}, {"id", id}});
  }
  // undo brings the removed object and its tasks back, and the task selected then
  while (s.snapshot()->undo_depth > 0) s.execute({{"cmd", "undo"}});
  EXPECT_EQ(s.snapshot()->scene->tasks.size(), tasks);
  EXPECT_EQ(s.snapshot()->task_id, selected);
}

TEST(SceneEdits, SetObjectShapeGivesTheObjectALibraryShape) {
  Session s;
  s.execute({{"cmd", "load"}, {"path", "gap"}});
  const std::string object = s.snapshot()->task.object;
  const std::vector<std::string> shapes = listShapes();
  ASSERT_FALSE(shapes.empty());
  const std::string shape = shapes.front() == s.snapshot()->scene->findObject(object)->shape ? shapes.back() : shapes.front();
  s.execute({{"cmd", "set_object_shape"}, {"id", object}, {"shape", shape}});
  const Polygon want = loadShape(shape);
  auto snap = s.snapshot();
  EXPECT_EQ(snap->scene->findObject(object)->shape, shape);
  ASSERT_EQ(snap->object.outer.size(), want.outer.size());  // the session's pushed object follows
  for (size_t i = 0; i < want.outer.size(); ++i) EXPECT_NEAR(norm(snap->object.outer[i] - want.outer[i]), 0, 1e-12);
  EXPECT_EQ(pathOf(s, {{"cmd", "set_object_shape"}, {"id", object}, {"shape", "no-such-shape"}}), "/shape");
  EXPECT_EQ(pathOf(s, {{"cmd", "set_object_shape"}, {"id", "nobody"}, {"shape", shape}}), "/id");
  EXPECT_EQ(s.snapshot()->undo_depth, 1u);  // refused edits leave no history
}

TEST(SceneEdits, StartAndGoalEditsAreTheScenesAndUndoable) {
  Session s;
  s.execute({{"cmd", "load"}, {"path", "gap"}});
  s.setParams(kQuick);
  s.buildCSpace();
  const Task before = s.snapshot()->task;
  s.execute({{"cmd", "set_start"}, {"x", before.start.x + 0.01}, {"y", before.start.y}, {"theta_deg", 20}});
  auto snap = s.snapshot();
  const Task* t = snap->scene->findTask(snap->task_id);
  ASSERT_TRUE(t);
  EXPECT_NEAR(t->start.x, before.start.x + 0.01, 1e-12);  // the scene's task, not only the session's copy
  EXPECT_NEAR(radToDeg(t->start.theta), 20, 1e-9);
  EXPECT_NEAR(snap->task.start.x, t->start.x, 1e-12);
  EXPECT_TRUE(snap->has_cspace);  // a pose edit keeps the C-space
  s.execute({{"cmd", "undo"}});
  EXPECT_NEAR(s.snapshot()->task.start.x, before.start.x, 1e-12);
  EXPECT_TRUE(s.snapshot()->has_cspace);  // and so does its undo
  EXPECT_EQ(pathOf(s, {{"cmd", "set_goal"}, {"x", 0.1}, {"y", 0.1}, {"task", "no-task"}}), "/task");
}

TEST(SceneEdits, TheHistoryIsBoundedClearedByALoadAndSaysWhenEmpty) {
  Session s;
  s.execute({{"cmd", "load"}, {"path", "gap"}});
  EXPECT_THROW(s.execute({{"cmd", "undo"}}), NotReadyError);
  EXPECT_THROW(s.execute({{"cmd", "redo"}}), NotReadyError);
  const std::string id = s.snapshot()->scene->obstacles.back().id;
  const Vec2 c0 = areaCentroid(obstacle(s, id).polygon);
  const size_t n = Session::kUndoDepth + 5;
  for (size_t i = 0; i < n; ++i) s.execute({{"cmd", "move_obstacle"}, {"id", id}, {"dx", 0.0001}});
  EXPECT_EQ(s.snapshot()->undo_depth, Session::kUndoDepth);
  while (s.snapshot()->undo_depth > 0) s.execute({{"cmd", "undo"}});
  // the oldest 5 edits fell off: the obstacle stops 5 steps short of where it began
  EXPECT_NEAR(areaCentroid(obstacle(s, id).polygon).x - c0.x, 5 * 0.0001, 1e-9);
  EXPECT_EQ(s.snapshot()->redo_depth, Session::kUndoDepth);
  // a new edit drops the redo list; a load drops both
  s.execute({{"cmd", "move_obstacle"}, {"id", id}, {"dy", 0.001}});
  EXPECT_EQ(s.snapshot()->redo_depth, 0u);
  EXPECT_EQ(s.snapshot()->undo_depth, 1u);
  EXPECT_EQ(toJson(*s.snapshot(), false)["undo"], (json{{"undo", 1}, {"redo", 0}}));
  s.execute({{"cmd", "load"}, {"path", "gap"}});
  EXPECT_EQ(s.snapshot()->undo_depth, 0u);
}

TEST(SceneEdits, AnEditDuringABuildSupersedesItAndTheRebuildMatchesTheFinalScene) {
  std::atomic<bool> building{false}, editing{false};  // before the session: its listener reads them
  Session s;
  s.execute({{"cmd", "load"}, {"path", "clutter"}});
  s.setParams({{"grid_nx", 200}, {"grid_ny", 200}, {"grid_nt", 90}});  // a build that takes a while
  // the worker holds the build at its start (bounded) until the edit is on its way, so that the edit
  // comes during the build however loaded the machine is
  s.onSnapshot([&](std::shared_ptr<const Snapshot> sn) {
    if (sn->status != SessionStatus::Building || building.exchange(true)) return;
    for (int i = 0; i < 2000 && !editing; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  });
  s.submit({{"cmd", "build_cspace"}});
  ASSERT_TRUE(waitFor([&] { return building.load(); }, 10000)) << statusName(s.snapshot()->status);
  const std::string id = s.snapshot()->scene->obstacles.back().id;
  const Vec2 c0 = areaCentroid(obstacle(s, id).polygon);
  // not refused (it was a BusyError): the build is cancelled and the edit goes through at once
  const auto t0 = std::chrono::steady_clock::now();
  editing = true;
  EXPECT_EQ(s.execute({{"cmd", "move_obstacle"}, {"id", id}, {"dx", 0.02}})["ok"], true);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_NEAR(areaCentroid(obstacle(s, id).polygon).x - c0.x, 0.02, 1e-12);
  EXPECT_FALSE(s.snapshot()->has_cspace);
  EXPECT_TRUE(s.rebuildPending() || isWorking(s.snapshot()->status));  // the rebuild waits for edits to settle
  // a second edit while the rebuild waits (or runs) goes through too
  s.submit({{"cmd", "rotate_obstacle"}, {"id", id}, {"deg", 15}});
  s.waitIdle();
  s.onSnapshot(nullptr);
  auto snap = s.snapshot();
  ASSERT_TRUE(snap->has_cspace) << statusName(snap->status) << ": " << snap->message;
  EXPECT_EQ(snap->status, SessionStatus::Idle);
  const OccupancyGrid want = expectedGrid(s);
  EXPECT_EQ(snap->occupancy->occ, want.occ) << "the C-space is not that of the final scene";
  EXPECT_EQ(snap->undo_depth, 2u);
  RecordProperty("edit_ms", std::to_string(ms));
}

TEST(SceneEdits, WithKeepCSpaceTheRebuildWaitsForEditsToSettle) {
  Session s;
  s.keepCSpace(true);
  s.execute({{"cmd", "load"}, {"path", "gap"}});
  s.setParams(kQuick);
  s.waitIdle();
  ASSERT_TRUE(s.snapshot()->has_cspace);
  ASSERT_TRUE(s.snapshot()->facets);  // the facet mesh comes with keepCSpace
  std::atomic<int> builds{0};
  std::atomic<bool> was_building{false};
  s.onSnapshot([&](std::shared_ptr<const Snapshot> sn) {
    const bool b = sn->status == SessionStatus::Building;
    if (b && !was_building) ++builds;
    was_building = b;
  });
  const std::string id = s.snapshot()->scene->obstacles.back().id;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < 5; ++i) s.execute({{"cmd", "move_obstacle"}, {"id", id}, {"dx", 0.002}});
  const auto took = std::chrono::steady_clock::now() - t0;
  EXPECT_TRUE(s.rebuildPending());
  EXPECT_TRUE(s.busy());  // waitIdle waits for the put-off rebuild
  s.waitIdle();
  s.onSnapshot(nullptr);
  auto snap = s.snapshot();
  ASSERT_TRUE(snap->has_cspace);
  ASSERT_TRUE(snap->facets);
  EXPECT_EQ(snap->occupancy->occ, expectedGrid(s).occ);
  // five edits inside the delay: one rebuild, not five
  if (took < Session::kRebuildDelay) EXPECT_EQ(builds.load(), 1);
  else EXPECT_GE(builds.load(), 1);
}

TEST(SceneEdits, WithoutKeepCSpaceAnIdleEditBuildsNothing) {
  Session s;
  s.execute({{"cmd", "load"}, {"path", "gap"}});
  s.setParams(kQuick);
  s.buildCSpace();
  const std::string id = s.snapshot()->scene->obstacles.back().id;
  s.execute({{"cmd", "move_obstacle"}, {"id", id}, {"dx", 0.002}});
  EXPECT_FALSE(s.rebuildPending());  // the browser asks for its C-space itself
  s.waitIdle();
  EXPECT_FALSE(s.snapshot()->has_cspace);
}

TEST(SceneEdits, CancelDropsAPutOffRebuild) {
  Session s;
  s.keepCSpace(true);
  s.execute({{"cmd", "load"}, {"path", "gap"}});
  EXPECT_TRUE(s.rebuildPending());
  s.cancel();
  EXPECT_FALSE(s.rebuildPending());
  s.waitIdle();
  EXPECT_FALSE(s.snapshot()->has_cspace);
}
