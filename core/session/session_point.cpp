// The Session's point-robot domain (§1.2, core/point/point_domain.h): the chapter-1 scene instead of
// a pushing or car scene; point_run runs LCNP, the plain map and the behaviours from one seed.
#include "core/session/session_state.h"
#include "core/util/error.h"

namespace lcnp {

bool isPointSceneRef(const std::string& path_or_name) { return path_or_name.rfind("point:", 0) == 0; }

void Session::clearPointScene() {
  st_->point_scene.reset();
  st_->point_scene_name.clear();
  st_->point_runs.reset();
}

void Session::doSetPointScene(const std::string& ref) {
  const std::string name = isPointSceneRef(ref) ? ref.substr(6) : ref;
  PointScene sc = pointSceneNamed(name);  // InputError naming the scenes for another name
  State& s = *st_;
  dropPushScene();
  s.car_scene.reset();
  s.car_run.reset();
  s.domain = SessionDomain::Point;
  s.point_scene_name = name;
  s.point_scene = std::make_shared<const PointScene>(sc);
  s.point_runs.reset();
  publish(SessionStatus::Idle);
}

std::vector<std::pair<PointMethod, PointRun>> Session::doRunPoint(uint64_t seed, int budget) {
  State& s = *st_;
  if (s.domain != SessionDomain::Point || !s.point_scene)
    throw DomainError("", "/cmd", "the session holds no point scene: load point:fig1-3 or point:fig1-4b first");
  if (budget < 1 || budget > 100000) throw InputError("", "/budget", "must be in [1, 100000]");
  publish(SessionStatus::Running);
  std::vector<std::pair<PointMethod, PointRun>> runs;
  PointRunOptions opt;  // the thesis's errors (Fig. 1-17)
  opt.seed = seed;
  opt.max_steps = budget;
  for (PointMethod m : {PointMethod::Lcnp, PointMethod::PlainMap, PointMethod::Behaviours}) {
    opt.method = m;
    runs.emplace_back(m, ::lcnp::runPoint(*s.point_scene, opt));
  }
  s.point_runs = std::make_shared<const std::vector<std::pair<PointMethod, PointRun>>>(runs);
  std::string msg;
  for (const auto& [m, r] : runs)
    msg += std::string(msg.empty() ? "" : ", ") + pointMethodName(m) + (r.success ? " in the hole after " : " not in the hole after ") +
           std::to_string(r.steps);
  publish(runs.front().second.success ? SessionStatus::Succeeded : SessionStatus::Failed, msg);
  return runs;
}

} // namespace lcnp
