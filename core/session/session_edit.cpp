// Scene edits on the Session: each edit is applied to a copy of the scene, validated, committed
// with the state before it on a bounded undo history, and supersedes long work on the old scene
// (cancelled or dropped from the queue) instead of being refused while it goes. The C-space
// rebuild an edit forces is put off until edits settle (Session::kRebuildDelay).
#include "core/session/pose_check.h"
#include "core/session/session_state.h"

#include "core/scene/scene_edit.h"
#include "core/scene/scene_io.h"

namespace lcnp {

// ---------------------------------------------------------------------------------------------
// Superseding and the put-off rebuild

void Session::supersede() {
  bool superseded = false;
  {
    std::lock_guard<std::mutex> l(q_mu_);
    // dropped queued jobs: their synchronous callers see "cancelled before it ran"
    for (auto it = queue_.begin(); it != queue_.end();) {
      if (it->supersedable) {
        it = queue_.erase(it);
        superseded = true;
      } else {
        ++it;
      }
    }
    // under q_mu_, so the token the worker re-arms for its next job is not hit
    if (running_job_ && running_supersedable_) {
      cancel_.cancel();
      superseded = true;
    }
  }
  if (superseded) scheduleRebuild();
}

void Session::scheduleRebuild() {
  {
    std::lock_guard<std::mutex> l(q_mu_);
    rebuild_at_ = std::chrono::steady_clock::now() + kRebuildDelay;
  }
  q_cv_.notify_one();
}

void Session::keepCSpace(bool on) { keep_cspace_ = on; }

bool Session::rebuildPending() const {
  std::lock_guard<std::mutex> l(q_mu_);
  return rebuild_at_.has_value();
}

void Session::doRebuild() {
  State& s = *st_;
  if (!s.scene || s.domain != SessionDomain::Push) return;
  try {
    doBuildCSpace();
    if (keep_cspace_) doFacets();  // publishes
    else publish(SessionStatus::Idle);
  } catch (const std::exception& e) {
    if (std::string(e.what()) != "cancelled") publish(SessionStatus::Error, e.what());  // a cancel published already
  }
}

// ---------------------------------------------------------------------------------------------
// Committing an edit

void Session::adoptEdited(Scene sc, const std::string& task_id, bool geometry) {
  State& s = *st_;
  const Task* t = sc.findTask(task_id);
  if (!t) t = &sc.tasks.front();
  const Object* o = sc.findObject(t->object);
  if (!o) throw InputError(sc.source_file, "/tasks", "task '" + t->id + "' names unknown object '" + t->object + "'");
  if (t->id != s.task_id) {
    s.accepted[0].reset();
    s.accepted[1].reset();
  }
  s.task_id = t->id;
  s.task = *t;
  s.object = *o;
  *s.scene = std::move(sc);  // t and o are copied above
  s.scene_view = std::make_shared<const Scene>(*s.scene);
  if (geometry) ++s.scene_rev;
  invalidate(geometry, geometry);
  publish(SessionStatus::Idle);
}

void Session::commitEdit(Scene edited, bool geometry) {
  State& s = *st_;
  validateScene(edited);
  if (edited.tasks.empty()) throw InputError("", "/tasks", "the edit would leave the scene no task");
  s.undo.push_back({*s.scene, s.task_id});
  if (s.undo.size() > kUndoDepth) s.undo.pop_front();
  s.redo.clear();
  adoptEdited(std::move(edited), s.task_id, geometry);
}

void Session::editScene(const std::function<void(Scene&)>& change, bool geometry) {
  runSync([&] {
    State& s = *st_;
    requirePushDomain("editing the scene");
    if (!s.scene) throw InputError("", "", "no scene loaded");
    Scene copy = *s.scene;
    change(copy);
    commitEdit(std::move(copy), geometry);
  });
}

namespace {
bool sameGeometry(const Scene& a, const Scene& b) {
  const nlohmann::json ja = sceneToJson(a), jb = sceneToJson(b);
  return ja.value("obstacles", nlohmann::json()) == jb.value("obstacles", nlohmann::json()) &&
         ja.value("objects", nlohmann::json()) == jb.value("objects", nlohmann::json()) &&
         ja.value("workspace", nlohmann::json()) == jb.value("workspace", nlohmann::json());
}
} // namespace

void Session::stepHistory(bool redo) {
  runSync([&] {
    State& s = *st_;
    requirePushDomain(redo ? "redo" : "undo");
    auto& from = redo ? s.redo : s.undo;
    auto& to = redo ? s.undo : s.redo;
    if (!s.scene || from.empty()) throw NotReadyError("", "/cmd", redo ? "nothing to redo" : "nothing to undo");
    SceneState back = std::move(from.back());
    from.pop_back();
    to.push_back({*s.scene, s.task_id});
    const bool geometry = !sameGeometry(back.scene, *s.scene);  // a start or goal edit keeps the C-space
    adoptEdited(std::move(back.scene), back.task_id, geometry);
  });
}

void Session::undo() { stepHistory(false); }
void Session::redo() { stepHistory(true); }

// ---------------------------------------------------------------------------------------------
// The edits

namespace {
Task& selectedTask(Scene& sc, const std::string& id) {
  for (Task& t : sc.tasks)
    if (t.id == id) return t;
  throw InputError(sc.source_file, "/task", "no task '" + id + "'");
}
Obstacle& obstacleOf(Scene& sc, const std::string& id) {
  if (Obstacle* o = findObstacle(sc, id)) return *o;
  throw InputError("", "/id", "no obstacle '" + id + "'");
}
} // namespace

void Session::setTaskPose(const Pose2& p, const std::string& task, bool goal) {
  editScene(
      [&](Scene& sc) {
        Task& t = selectedTask(sc, task.empty() ? st_->task_id : task);
        const Object* o = sc.findObject(t.object);
        if (!o) throw InputError("", "/task", "task '" + t.id + "' names unknown object '" + t.object + "'");
        if (auto why = outsideWorkspace(o->polygon, p, sc.workspace)) throw InputError("", goal ? "/goal" : "/start", *why);
        (goal ? t.goal : t.start) = p;
      },
      false);
}

void Session::setStart(const Pose2& start, const std::string& task) { setTaskPose(start, task, false); }
void Session::setGoal(const Pose2& goal, const std::string& task) { setTaskPose(goal, task, true); }

void Session::addObstacle(const Obstacle& o) {
  editScene(
      [&](Scene& sc) {
        if (findObstacle(sc, o.id) || sc.findObject(o.id)) throw InputError("", "/obstacle/id", "the id '" + o.id + "' is taken");
        sc.obstacles.push_back(o);
      },
      true);
}

void Session::moveObstacle(const std::string& id, Vec2 d) {
  editScene([&](Scene& sc) { translateObstacle(obstacleOf(sc, id), d); }, true);
}

void Session::rotateObstacle(const std::string& id, double dtheta) {
  editScene([&](Scene& sc) { ::lcnp::rotateObstacle(obstacleOf(sc, id), dtheta); }, true);
}

void Session::replaceObstacle(const Obstacle& o) {
  editScene([&](Scene& sc) { obstacleOf(sc, o.id) = o; }, true);
}

void Session::removeObstacle(const std::string& id) {
  editScene(
      [&](Scene& sc) {
        Obstacle& o = obstacleOf(sc, id);
        sc.obstacles.erase(sc.obstacles.begin() + (&o - sc.obstacles.data()));
      },
      true);
}

void Session::removeObject(const std::string& id) {
  editScene(
      [&](Scene& sc) {
        if (!::lcnp::removeObject(sc, id)) throw InputError("", "/id", "no object '" + id + "'");
        if (sc.tasks.empty()) throw InputError("", "/id", "removing '" + id + "' would leave the scene no task");
      },
      true);
}

void Session::setObjectShape(const std::string& id, const std::string& shape) {
  editScene(
      [&](Scene& sc) {
        for (Object& o : sc.objects)
          if (o.id == id) {
            try {
              o.polygon = loadShape(shape);
            } catch (const InputError& e) {
              throw InputError("", "/shape", e.reason);
            }
            o.shape = shape;
            return;
          }
        throw InputError("", "/id", "no object '" + id + "'");
      },
      true);
}

nlohmann::json Session::doAcceptSnap() {
  requirePushDomain("accepting a snapped pose");
  State& s = *st_;
  if (!s.scene) throw InputError("", "", "no scene loaded");
  doBuildCSpace();  // the snapped pose is the C-space's nearest free cell
  nlohmann::json moved = nlohmann::json::array();
  Scene copy = *s.scene;
  Task& t = selectedTask(copy, s.task_id);
  std::optional<Pose2> accepted[2] = {s.accepted[0], s.accepted[1]};
  for (const PoseCheck& c : checkPoses(*s.scene, s.object.polygon, s.task, s.grid.get(), s.accepted)) {
    if (!c.blocked()) continue;
    if (!c.snapped) throw InputError("", "/task/" + c.which, blockedMessage(c, "accept_snap"));
    const int n = c.which == "start" ? 0 : 1;
    (n == 0 ? t.start : t.goal) = *c.snapped;
    accepted[n] = *c.snapped;  // taken as it is even if the object there still touches the obstacle
    moved.push_back(toJson(c));
  }
  if (!moved.empty()) {
    commitEdit(std::move(copy), false);  // an undoable edit of the task; the C-space stays
    s.accepted[0] = accepted[0];
    s.accepted[1] = accepted[1];
  }
  publish(SessionStatus::Idle);
  return {{"ok", true}, {"moved", moved}};
}

} // namespace lcnp
