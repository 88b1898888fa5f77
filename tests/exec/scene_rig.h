#pragma once
// A library scene made ready for the verifier and the improvement loop without a Session: its
// C-space at a chosen resolution, a controller library, a SimWorld per seed under the scene's
// error models (the real pushing simulator throughout).
#include "core/cspace/cspace.h"
#include "core/exec/improve.h"
#include "core/scene/scene_io.h"

#include <memory>
#include <stdexcept>
#include <string>

namespace lcnp::testing {

struct SceneRig {
  Scene scene;
  Task task;
  Object object;
  std::shared_ptr<const OccupancyGrid> grid;
  std::shared_ptr<ControllerLibrary> library;
  std::function<std::shared_ptr<ControllerLibrary>()> make_library;
  SeededWorldFactory world;
  EngineParams params;
  double d_max = 0;

  ImproveInputs inputs() const { return {grid, nullptr, make_library, world, task, params}; }
  VerifyInputs verifyInputs() const { return {grid, nullptr, make_library, world, task, params}; }
};

inline SceneRig makeSceneRig(const std::string& env, const std::string& task_id, GridSpec spec) {
  SceneRig r;
  r.scene = loadScene(std::string(LCNP_TEST_ASSETS) + "/environments/" + env + ".json");
  const Task* t = r.scene.findTask(task_id);
  if (!t) throw std::runtime_error("no task " + task_id + " in " + env);
  r.task = *t;
  r.object = *r.scene.findObject(t->object);
  spec.workspace = r.scene.workspace;
  std::vector<Polygon> obstacles = obstaclePolygons(r.scene.obstacles);
  r.grid = std::make_shared<const OccupancyGrid>(buildOccupancy(r.object.polygon, obstacles, spec));
  PushEnvironment envr;
  envr.object = r.object.polygon;
  envr.obstacles = r.scene.obstacles;
  envr.workspace = r.scene.workspace;
  PushParams pp;
  if (r.object.support) pp.support = *r.object.support;
  if (r.object.mu_contact) pp.mu_contact = *r.object.mu_contact;
  pp.step = 0.001;  // the coarser step the session scenarios use, to keep each test short
  PushEnvironment free = envr;
  free.obstacles.clear();
  free.workspace = {-1e3, -1e3, 1e3, 1e3};
  const Polygon shape = r.object.polygon;
  // Not the app's controller (three push lengths, 12 mm standoff): these scenarios keep the one they
  // were made with, the thesis's single push length d and a 1 cm standoff. With the fine lengths the
  // bar's first path through the gap leaves the improvement loop nothing to gain (its final path stays
  // round 0's), and the loop's §4.2.7 target is what they test.
  ControllerParams cp;
  cp.actions.length_levels = 1;
  cp.actions.standoff = 0.01;
  r.make_library = [shape, envr, free, pp, cp] {
    return std::make_shared<ControllerLibrary>(shape, cp, makePushSimulator(envr, pp, 1), makePushSimulator(free, pp, 1));
  };
  r.library = r.make_library();
  r.d_max = r.library->dMax();
  SimWorldConfig wc;
  wc.errors = r.scene.errors;
  const Pose2 start = r.task.start;
  r.world = [envr, pp, wc, start](uint64_t seed) -> std::shared_ptr<World> {
    SimWorldConfig w = wc;
    w.seed = seed;
    return std::make_shared<SimWorld>(makePushSimulator(envr, pp, seed * 7919 + 17), start, w);
  };
  // the app's engine defaults (EngineParams{}) but for this one:
  r.params.prebuild_contexts = false;  // controllers built when met: shorter tests
  return r;
}

} // namespace lcnp::testing
