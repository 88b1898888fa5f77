#pragma once
// The Session: the one facade that the CLI, the GUI and the web server drive. It owns the scene, the
// parameters, the C-space, the controller library and the engine; long work runs on a worker thread
// the Session owns and can be cancelled. Callers post commands or call the synchronous API (which
// runs the same command on the worker and waits); they read immutable snapshots. Thread-safe.
#include "core/control/library.h"
#include "core/cspace/cspace.h"
#include "core/exec/engine.h"
#include "core/exec/improve.h"
#include "core/session/camera_view.h"
#include "core/session/command.h"
#include "core/session/params.h"
#include "core/session/profiles.h"
#include "core/session/snapshot.h"

#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

namespace lcnp {

/// What a backend gets to make its World for one run.
struct WorldContext {
  const Scene& scene;              // the whole scene (camera calibration, object heights, …)
  const Object& object;            // the pushed object
  const PushEnvironment& env;      // the object among the obstacles and the workspace
  const Params& params;
  const PushParams& push;          // simulator settings for the object (its support model and μ_c applied)
  Pose2 start;                     // the task's start (a simulation starts there; hardware ignores it)
  uint64_t seed = 1;
  const nlohmann::json& options;   // the backend's options, e.g. {"address": "HOST:PORT"}
};

/// Makes a World for a backend name ("sim" and "rig" built in). Throws InputError for bad options
/// and WorldFault when the hardware cannot be reached.
using WorldFactory = std::function<std::shared_ptr<World>(const WorldContext& ctx)>;

/// The environment the pushed object lives among (the scene's obstacles, the workspace).
PushEnvironment environmentOf(const Scene& s, const Object& object);
/// The "sim" backend: SimWorld with the parameters' error models.
std::shared_ptr<World> makeSimWorld(const WorldContext& c);
/// The controller library for an object: tables learned by simulation among the obstacles (context
/// controllers) and in open space (the free-space controller).
std::shared_ptr<ControllerLibrary> makeControllerLibrary(const PushEnvironment& env, const Object& object,
                                                         const Params& p, uint64_t seed);

/// "point:NAME": the point robot's scene NAME (fig1-3, fig1-4b), not a file.
bool isPointSceneRef(const std::string& path_or_name);

class Session {
 public:
  Session();
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  // ---- synchronous API (blocks; bad input throws InputError; the state is unchanged then) ----
  /// Loads a scene file or a library name ("peg-in-hole"); selects its first task.
  /// A pushing scene, or a car scene (isCarSceneRef) which turns the session to the car domain.
  void loadScene(const std::string& path_or_name);
  /// Replaces the scene (validated); selects its first task.
  void setScene(const Scene& scene);
  /// Selects a task by id ("" = the scene's first).
  void selectTask(const std::string& id);
  /// Moves a task's start or goal (task "" = the selected one); an undoable scene edit.
  void setStart(const Pose2& start, const std::string& task = "");
  void setGoal(const Pose2& goal, const std::string& task = "");
  void addObstacle(const Obstacle& o);
  /// Translates an obstacle (its polygon and wall) by d.
  void moveObstacle(const std::string& id, Vec2 d);
  void removeObstacle(const std::string& id);
  /// Turns an obstacle by dtheta (radians) about its area centroid.
  void rotateObstacle(const std::string& id, double dtheta);
  /// Replaces the obstacle of o.id (its shape, polygon and pose).
  void replaceObstacle(const Obstacle& o);
  /// Removes an object and the tasks that push it (refused when no task would be left).
  void removeObject(const std::string& id);
  /// Gives an object a library shape (assets/shapes/).
  void setObjectShape(const std::string& id, const std::string& shape);
  /// Scene edits (the commands with CommandSpec::edits_scene other than load and select_task)
  /// are kept in a bounded history of scene states: undo restores the state before the last edit,
  /// redo the one undone. NotReadyError when there is nothing to undo or redo. A load clears it.
  void undo();
  void redo();
  static constexpr size_t kUndoDepth = 100;
  void setParam(const std::string& name, const nlohmann::json& value);
  /// Sets several parameters ({name: value}), all or none.
  void setParams(const nlohmann::json& values);
  /// Starts the parameters again from a profile (core/session/profiles.h) on the current scene: the
  /// defaults, the scene's own settings, the profile's values. InputError (listing the profiles) for an
  /// unknown name. Snapshots name the profile and every parameter set on top of it afterwards.
  void setProfile(const std::string& name);
  std::string profile() const;
  /// The current values (read from the latest snapshot: never waits for running work).
  Params params() const;
  /// Chooses the World backend ("sim", "rig"; others once registered) with its options
  /// (rig: {"address": "HOST:PORT"}). The next run uses it; no restart needed.
  void setBackend(const std::string& name, const nlohmann::json& options = nlohmann::json::object());
  static void registerBackend(const std::string& name, WorldFactory f);
  static std::vector<std::string> backends();

  /// Builds the C-space for the selected task's object (cached until the scene or grid changes).
  void buildCSpace();
  /// The selected object's C-space, built first when missing.
  std::shared_ptr<const OccupancyGrid> cspace();
  /// Takes `grid` as the selected object's C-space on the current grid parameters instead of
  /// building it (the batch builds one per scene and object and shares it between its threads); it
  /// stays until the scene, the object or the grid changes. InputError when its grid size or
  /// workspace is not the session's.
  void adoptCSpace(std::shared_ptr<const OccupancyGrid> grid);
  /// Plans the nominal path from the task's start to its goal; found or not, the result is returned.
  PlannedPath plan();
  /// One sense–context–act cycle of the run (a run is set up first when there is none).
  LogRecord step();
  /// Runs to completion (or until pause()/cancel()). Returns the run's metrics.
  RunMetrics run();
  /// Path improvement (§4.2.7, core/exec/improve.h) on the selected task: verify the plan in
  /// simulation over seeds, mark the trouble segments, replan, repeat. Uses a fresh controller
  /// library; leaves the session's path, run and controllers as they were. `progress` is called on
  /// the worker thread after each round. cancel() stops it.
  ImproveReport improve(const ImproveOptions& opt, const ImproveProgress& progress = {});

  // ---- the car domain (§4.3, docs/car.md) ----
  // A session holds a pushing scene or a car scene (Snapshot::domain); loading one replaces the
  // other. In the car domain the pushing calls (build C-space, plan, step, run, improve) are input
  // errors that say so; the parameters are shared (the car_* group and the seed).
  void loadCarScene(const std::string& path_or_name);
  void setCarScene(const CarScene& scene);
  /// Holonomic path + plain controller, k–δ table, backchaining and tracking (runCarScene) with
  /// carOptionsOf(params()); cancellable; the result is published in the snapshot (car_run).
  CarRunResult runCar();
  void postRunCar();
  /// Drops the run (keeps the C-space, path and controllers); the next step starts again from the start.
  void reset();
  /// Forgets the learned controllers (they are kept across runs otherwise, Fig. 4-32).
  void clearControllers();
  /// The current run's log (JSON Lines records); waits for queued and running work.
  std::vector<LogRecord> runLog() const;
  /// The current run's log as published so far (never waits; complete once the run is idle).
  std::vector<LogRecord> runLogSoFar() const;
  /// The facet mesh of the selected object's C-space (computed on first ask, cached with the grid).
  std::shared_ptr<const FacetMesh> facets();

  // ---- the point robot (§1.2, core/point/point_domain.h) ----
  // A third domain beside pushing and the car: "point:fig1-3" or "point:fig1-4b" (isPointSceneRef)
  // loads the chapter-1 scene; point_run runs LCNP, the plain map and the behaviours from one seed.
  void loadPointScene(const std::string& ref);
  /// The three methods from `seed` within `budget` actions (the thesis's errors, Fig. 1-17).
  std::vector<std::pair<PointMethod, PointRun>> runPoint(uint64_t seed, int budget);

  // ---- the hardware side (callable from any thread, never waits for a running job) ----
  /// The live World's status (World::status(); {} when there is no run): arm, link, faults.
  nlohmann::json backendStatus() const;
  /// Stops the arm now (World::emergencyStop) and pauses the run.
  void emergencyStop();
  /// The live World (null when there is no run), for panels that read its camera.
  std::shared_ptr<World> liveWorld() const;
  /// The camera panel: the rig's last frame, or the synthetic camera under the table rendering the
  /// scene with the pushed object at its current pose; with `detect`, the recognizer's findings
  /// (biased by the last pose). Reads the latest snapshot, so it never waits for a running job.
  CameraView camera(bool detect = true) const;

  /// Executes one JSON command, e.g. {"cmd": "set_param", "name": "k", "value": 5}, and returns its
  /// answer. The command is looked up in the command table (core/session/command.h, `describe`
  /// lists it); its arguments and domain are checked first. An Immediate command runs on the
  /// calling thread; the others run on the worker, and are refused (BusyError) while long work goes.
  /// Bad input throws InputError; the other domain's command DomainError; missing data NotReadyError.
  nlohmann::json execute(const nlohmann::json& cmd);
  /// As execute, but a Queued or Long command is queued on the worker and {"ok", "queued"} returned
  /// at once (a Long one is refused while long work goes); the checks throw before anything queues.
  nlohmann::json submit(const nlohmann::json& cmd);

  // ---- asynchronous API (returns at once; follow progress in snapshots) ----
  void postBuildCSpace();
  void postPlan();
  void postStep();
  void postRun();
  /// Posts a JSON command (as submit, never throws); errors show in the snapshot's status "error" and message.
  void post(const nlohmann::json& cmd);
  /// Stops a run after its current cycle; run() / postRun() continue it.
  void pause();
  /// Stops whatever is running (C-space build, planning, run) and drops queued work.
  void cancel();
  /// True while work is queued or running, or a C-space rebuild is waiting for edits to settle.
  bool busy() const;
  /// Waits until no work is queued or running (or waiting, as busy()).
  void waitIdle();
  /// A scene edit supersedes long work on the old scene (a C-space build, planning, a run: it is
  /// cancelled, or dropped from the queue) instead of waiting behind it, and the C-space rebuild it
  /// forces is put off until edits settle: kRebuildDelay after the last one. The rebuild happens
  /// when the edit superseded work, or always with keepCSpace(true) (the studio: its views show
  /// the C-space of the scene as it is edited; the facet mesh is rebuilt too then).
  void keepCSpace(bool on);
  /// A C-space rebuild is waiting for edits to settle.
  bool rebuildPending() const;
  static constexpr std::chrono::milliseconds kRebuildDelay{250};

  /// The latest snapshot (never null).
  std::shared_ptr<const Snapshot> snapshot() const;
  /// Called (on the worker thread) with every new snapshot.
  void onSnapshot(std::function<void(std::shared_ptr<const Snapshot>)> f);

 private:
  struct State;
  struct Job {
    std::function<void()> run;
    bool supersedable = false;  // long work on the scene that a scene edit cancels (supersede())
  };
  void worker();
  void enqueue(std::function<void()> job, bool supersedable = false);
  template <class F> auto callSync(F f, bool supersedable = false) -> decltype(f());
  /// callSync for the Session's files other than session.cpp (where the template lives).
  void runSync(const std::function<void()>& f);
  /// Before a scene edit (on the caller's thread): cancels the running supersedable job and drops
  /// the queued ones; when there were any, the C-space rebuild is scheduled (session_edit.cpp).
  void supersede();
  /// Puts the C-space rebuild kRebuildDelay from now (again, when one waits already).
  void scheduleRebuild();
  /// The rebuild job: the C-space of the scene as it is now, and its facets with keepCSpace.
  void doRebuild();
  /// Applies an edit to a copy of the scene and commits it (session_edit.cpp).
  void editScene(const std::function<void(Scene&)>& change, bool geometry);
  /// Commits an edited scene (validated): the state before goes on the undo history, the redo
  /// list is dropped. `geometry`: obstacles or objects changed (the C-space and controllers go).
  void commitEdit(Scene edited, bool geometry);
  /// Makes `sc` the scene (keeping the task `task_id` when it is still there) and publishes.
  void adoptEdited(Scene sc, const std::string& task_id, bool geometry);
  void stepHistory(bool redo);
  void setTaskPose(const Pose2& p, const std::string& task, bool goal);
  // Job bodies (run on the worker).
  void doSetScene(Scene s);
  void doSelectTask(const std::string& id);
  void doBuildCSpace();
  std::shared_ptr<const FacetMesh> doFacets();
  PlannedPath doPlan();
  LogRecord doStep();
  RunMetrics doRun();
  ImproveReport doImprove(const ImproveOptions& opt, const ImproveProgress& progress);  // session_improve.cpp
  void doSetCarScene(CarScene s);                                                       // session_car.cpp
  CarRunResult doRunCar();                                                              // session_car.cpp
  void requirePushDomain(const char* what) const;                                       // session_car.cpp
  void doSetPointScene(const std::string& ref);                                         // session_point.cpp
  std::vector<std::pair<PointMethod, PointRun>> doRunPoint(uint64_t seed, int budget);  // session_point.cpp
  void clearPointScene();                                                               // session_point.cpp
  /// Drops the pushing scene, its run and its C-space (a car or point scene replaces it).
  void dropPushScene();                                                                 // session_car.cpp
  void ensureEngine(const char* what);  // what: "step" or "run" (named when a pose refuses it)
  /// BlockedPoseError when the start or goal is not free and not accepted (session_poses.cpp).
  void refuseBlockedPose(const char* what) const;
  /// Moves each blocked pose to its snapped one and accepts it; the answer's "moved" names them.
  nlohmann::json doAcceptSnap();                                                     // session_poses.cpp
  void invalidate(bool cspace, bool controllers);
  void publish(SessionStatus status, const std::string& message = "");
  /// After a command failed on the worker: a status left at building/planning/running (which
  /// refuses other commands) becomes "error" with the reason, so cancel, reset and a backend switch work.
  void settleAfterFailure(const std::string& why);
  void dropLiveWorld();
  // The command table's guards: the arguments and the domain (DomainError).
  void checkCommand(const CommandSpec& spec, const nlohmann::json& cmd, SessionDomain domain) const;
  // The commands' functions reach the job bodies above (registered by area, command_*.cpp).
  friend void addSceneCommands(std::vector<CommandSpec>& out);
  friend void addRunCommands(std::vector<CommandSpec>& out);
  friend void addCarCommands(std::vector<CommandSpec>& out);
  friend void addPointCommands(std::vector<CommandSpec>& out);
  friend void addQueryCommands(std::vector<CommandSpec>& out);

  std::unique_ptr<State> st_;  // touched only on the worker thread
  struct CameraCache;                     // the recognizer built for the scene (session_camera.cpp)
  mutable std::mutex camera_mu_;
  mutable std::shared_ptr<CameraCache> camera_cache_;
  mutable std::mutex live_mu_;            // guards live_world_ and live_log_
  std::shared_ptr<World> live_world_;
  std::vector<LogRecord> live_log_;
  mutable std::mutex snap_mu_;
  std::shared_ptr<const Snapshot> snap_;
  std::function<void(std::shared_ptr<const Snapshot>)> listener_;
  uint64_t version_ = 0;

  mutable std::mutex q_mu_;
  std::condition_variable q_cv_, idle_cv_;
  std::deque<Job> queue_;
  bool running_job_ = false, stop_ = false;
  bool running_supersedable_ = false;
  std::optional<std::chrono::steady_clock::time_point> rebuild_at_;  // the put-off C-space rebuild
  std::atomic<bool> keep_cspace_{false};
  const CancelToken cancel_ = CancelToken::flag();  // re-armed before each job
  std::atomic<bool> pause_{false};
  std::atomic<double> progress_{0};
  std::thread thread_;
};

} // namespace lcnp
