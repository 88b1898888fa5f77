#pragma once
// The Session: the one facade that the CLI, the GUI and the web server drive. It owns the scene, the
// parameters, the C-space, the controller library and the engine; long work runs on a worker thread
// the Session owns and can be cancelled. Callers post commands or call the synchronous API (which
// runs the same command on the worker and waits); they read immutable snapshots. Thread-safe.
#include "core/control/library.h"
#include "core/exec/engine.h"
#include "core/session/params.h"
#include "core/session/snapshot.h"

#include <nlohmann/json.hpp>

#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

namespace lcnp {

/// Makes a World for a backend name ("sim" built in); more backends register here. `push` holds the
/// simulator settings for the task's object (its own support model and μ_c applied).
using WorldFactory = std::function<std::shared_ptr<World>(const PushEnvironment& env, const Params& params,
                                                          const PushParams& push, const Pose2& start, uint64_t seed)>;

/// The environment the pushed object lives among (the scene's obstacles, the workspace).
PushEnvironment environmentOf(const Scene& s, const Object& object);

class Session {
 public:
  Session();
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  // ---- synchronous API (blocks; bad input throws InputError; the state is unchanged then) ----
  /// Loads a scene file or a library name ("peg-in-hole"); selects its first task.
  void loadScene(const std::string& path_or_name);
  /// Replaces the scene (validated); selects its first task.
  void setScene(const Scene& scene);
  /// Selects a task by id ("" = the scene's first).
  void selectTask(const std::string& id);
  void setStart(const Pose2& start);
  void setGoal(const Pose2& goal);
  void addObstacle(const Obstacle& o);
  /// Translates an obstacle (its polygon and wall) by d.
  void moveObstacle(const std::string& id, Vec2 d);
  void removeObstacle(const std::string& id);
  void setParam(const std::string& name, const nlohmann::json& value);
  /// Sets several parameters ({name: value}), all or none.
  void setParams(const nlohmann::json& values);
  /// The current values (read from the latest snapshot: never waits for running work).
  Params params() const;
  /// Chooses the World backend ("sim"; others once registered).
  void setBackend(const std::string& name);
  static void registerBackend(const std::string& name, WorldFactory f);
  static std::vector<std::string> backends();

  /// Builds the C-space for the selected task's object (cached until the scene or grid changes).
  void buildCSpace();
  /// Plans the nominal path from the task's start to its goal; found or not, the result is returned.
  PlannedPath plan();
  /// One sense–context–act cycle of the run (a run is set up first when there is none).
  LogRecord step();
  /// Runs to completion (or until pause()/cancel()). Returns the run's metrics.
  RunMetrics run();
  /// Drops the run (keeps the C-space, path and controllers); the next step starts again from the start.
  void reset();
  /// Forgets the learned controllers (they are kept across runs otherwise, Fig. 4-32).
  void clearControllers();
  /// The current run's log (JSON Lines records); waits for queued and running work.
  std::vector<LogRecord> runLog() const;

  /// Executes one JSON command, e.g. {"cmd": "set_param", "name": "k", "value": 5}; returns a result
  /// object. Commands: load, select_task, set_start, set_goal, add_obstacle, move_obstacle,
  /// remove_obstacle, set_param, set_params, set_backend, build_cspace, plan, step, run, reset,
  /// clear_controllers, pause, cancel, snapshot, params. Bad commands throw InputError.
  nlohmann::json execute(const nlohmann::json& cmd);

  // ---- asynchronous API (returns at once; follow progress in snapshots) ----
  void postBuildCSpace();
  void postPlan();
  void postStep();
  void postRun();
  /// Posts a JSON command (as execute); errors show in the snapshot's status "error" and message.
  void post(const nlohmann::json& cmd);
  /// Stops a run after its current cycle; run() / postRun() continue it.
  void pause();
  /// Stops whatever is running (C-space build, planning, run) and drops queued work.
  void cancel();
  bool busy() const;
  /// Waits until no work is queued or running.
  void waitIdle();

  /// The latest snapshot (never null).
  std::shared_ptr<const Snapshot> snapshot() const;
  /// Called (on the worker thread) with every new snapshot.
  void onSnapshot(std::function<void(std::shared_ptr<const Snapshot>)> f);

 private:
  struct State;
  void worker();
  void enqueue(std::function<void()> job);
  template <class F> auto callSync(F f) -> decltype(f());
  // Job bodies (run on the worker).
  void doSetScene(Scene s);
  void doSelectTask(const std::string& id);
  void doBuildCSpace();
  PlannedPath doPlan();
  LogRecord doStep();
  RunMetrics doRun();
  void ensureEngine();
  void invalidate(bool cspace, bool controllers);
  void publish(const std::string& status, const std::string& message = "");
  nlohmann::json doExecute(const nlohmann::json& cmd);

  std::unique_ptr<State> st_;  // touched only on the worker thread
  mutable std::mutex snap_mu_;
  std::shared_ptr<const Snapshot> snap_;
  std::function<void(std::shared_ptr<const Snapshot>)> listener_;
  uint64_t version_ = 0;

  mutable std::mutex q_mu_;
  std::condition_variable q_cv_, idle_cv_;
  std::deque<std::function<void()>> queue_;
  bool running_job_ = false, stop_ = false;
  std::atomic<bool> cancel_{false}, pause_{false};
  std::atomic<double> progress_{0};
  std::thread thread_;
};

} // namespace lcnp
