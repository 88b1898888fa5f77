// The Session's car domain (§4.3, docs/car.md): a car scene instead of a pushing scene, planned and
// tracked by runCarScene on the worker like every other long job.
#include "core/session/session_state.h"
#include "core/util/error.h"

namespace lcnp {

void Session::dropPushScene() {
  State& s = *st_;
  dropLiveWorld();
  s.engine.reset();
  s.world.reset();
  s.trail.clear();
  s.sensed_trail.clear();
  invalidate(true, true);
  s.scene.reset();
  s.scene_view.reset();
  s.undo.clear();  // the pushing scene's edit history goes with it
  s.redo.clear();
  s.task_id.clear();
  s.task = Task{};
  s.object = Object{};
  ++s.scene_rev;
}

void Session::doSetCarScene(CarScene sc) {
  // parseCarScene has validated it; a scene built in code is checked the same way
  sc = parseCarScene(carSceneToJson(sc), sc.source_file.empty() ? "<car scene>" : sc.source_file);
  State& s = *st_;
  dropPushScene();
  s.domain = SessionDomain::Car;
  s.car_scene = std::make_shared<const CarScene>(std::move(sc));
  s.car_run.reset();
  clearPointScene();
  publish(SessionStatus::Idle);
}

CarRunResult Session::doRunCar() {
  State& s = *st_;
  if (s.domain != SessionDomain::Car || !s.car_scene)
    throw DomainError("", "/cmd", "the session holds no car scene: load one first (assets/car/, docs/car.md)");
  CarOptions o = carOptionsOf(s.params);
  o.cancel = cancel_;
  progress_ = 0;
  publish(SessionStatus::Planning);
  CarRunResult r;
  try {
    r = runCarScene(*s.car_scene, o);
  } catch (const Cancelled&) {
    publish(SessionStatus::Idle, "cancelled");
    throw;
  }
  s.car_run = std::make_shared<const CarRunResult>(r);
  progress_ = 1;
  publish(r.success ? SessionStatus::Succeeded : SessionStatus::Failed, r.reason);
  return r;
}

void Session::requirePushDomain(const char* what) const {
  if (st_->domain == SessionDomain::Point)
    throw DomainError("", "/cmd", "the session holds the point robot's scene ('" + st_->point_scene_name + "'): " + what +
                                     " is for pushing scenes; use point_run, or load a pushing scene");
  if (st_->domain == SessionDomain::Car)
    throw DomainError("", "/cmd", std::string("the session holds a car scene ('") +
                                     (st_->car_scene ? st_->car_scene->name : std::string()) + "'): " + what +
                                     " is for pushing scenes; use car_run, or load a pushing scene");
}

} // namespace lcnp
