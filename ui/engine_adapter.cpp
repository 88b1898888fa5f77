#include "ui/engine_adapter.h"

#include "core/util/error.h"

#include <algorithm>
#include <chrono>

namespace lcnp::ui {
namespace {

double nowSeconds() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

constexpr double kDebounceSeconds = 0.25;  // a drag hands over its scene when it settles

} // namespace

struct EngineAdapter::FacetJob {
  std::thread thread;
  std::atomic<bool> done{false};
  std::shared_ptr<const OccupancyGrid> grid;  // the grid these facets belong to
  std::shared_ptr<FacetMesh> mesh;
  size_t count = 0;
  std::string error;
};

EngineAdapter::EngineAdapter() : snap_(session_.snapshot()) {}

EngineAdapter::~EngineAdapter() {
  session_.cancel();
  if (facets_) retired_.push_back(facets_);
  for (auto& j : retired_)
    if (j->thread.joinable()) j->thread.join();
}

void EngineAdapter::setScene(const Scene& s, int task) {
  scene_ = s;
  task_ = (task >= 0 && task < int(s.tasks.size())) ? task : 0;
  running_ = false;
  changed_at_ = nowSeconds();
  pending_ = true;
}

void EngineAdapter::pushScene() {
  pending_ = false;
  error_.clear();
  session_.cancel();
  try {
    session_.setScene(scene_);
    if (!scene_.tasks.empty()) session_.selectTask(scene_.tasks[size_t(task_)].id);
    session_.postBuildCSpace();
  } catch (const std::exception& e) {
    error_ = e.what();
  }
}

void EngineAdapter::takeSnapshot() {
  snap_ = session_.snapshot();
  if (snap_->occupancy == grid_seen_) return;
  grid_seen_ = snap_->occupancy;
  if (facets_) {
    retired_.push_back(facets_);
    facets_.reset();
  }
  ++version_;
  if (!grid_seen_) {
    cspace_.reset();
    return;
  }
  auto d = std::make_shared<CSpaceData>();
  d->grid = grid_seen_;
  d->build_ms = snap_->cspace_ms;
  cspace_ = d;
  object_ = snap_->object;
  obstacles_ = snap_->scene ? obstaclePolygons(snap_->scene->obstacles) : std::vector<Polygon>{};
  auto job = std::make_shared<FacetJob>();
  job->grid = grid_seen_;
  facets_ = job;
  job->thread = std::thread([job, object = object_, obstacles = obstacles_] {
    try {
      std::vector<Facet> f = computeFacets(object, obstacles);
      job->count = f.size();
      job->mesh = std::make_shared<FacetMesh>(facetMesh(object, obstacles, f));
    } catch (const std::exception& e) {
      job->error = e.what();
    }
    job->done = true;
  });
}

void EngineAdapter::poll() {
  for (size_t i = 0; i < retired_.size();) {
    if (retired_[i]->done) {
      retired_[i]->thread.join();
      retired_.erase(retired_.begin() + long(i));
    } else {
      ++i;
    }
  }
  if (pending_ && nowSeconds() - changed_at_ >= kDebounceSeconds) pushScene();
  takeSnapshot();
  if (facets_ && facets_->done) {
    facets_->thread.join();
    if (facets_->mesh && cspace_ && cspace_->grid == facets_->grid) {
      auto d = std::make_shared<CSpaceData>(*cspace_);
      d->mesh = facets_->mesh;
      d->facet_count = facets_->count;
      cspace_ = d;
      ++version_;
    } else if (!facets_->error.empty()) {
      error_ = "facets: " + facets_->error;
    }
    facets_.reset();
  }
  // paced runs: one step at a time, at `speed` steps per second
  if (running_) {
    const SessionStatus st = snap_->status;
    if (st == SessionStatus::Succeeded || st == SessionStatus::Failed || st == SessionStatus::Error) {
      running_ = false;
    } else if (speed > 0 && !session_.busy() && nowSeconds() - last_step_ >= 1.0 / speed) {
      last_step_ = nowSeconds();
      session_.postStep();
    }
  }
}

bool EngineAdapter::waitIdle(double timeout_s) {
  const double until = nowSeconds() + timeout_s;
  if (pending_) pushScene();
  while (session_.busy() && nowSeconds() < until) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  poll();
  return !session_.busy();
}

bool EngineAdapter::waitCSpace(double timeout_s) {
  const double until = nowSeconds() + timeout_s;
  if (pending_) pushScene();
  while (nowSeconds() < until) {
    poll();
    if (!error_.empty() && !session_.busy()) return false;
    if (cspace_ && cspace_->mesh && !session_.busy()) return true;
    if (!cspace_ && !session_.busy() && !facets_) session_.postBuildCSpace();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

CSpaceStatus EngineAdapter::status() const {
  CSpaceStatus s;
  s.error = error_;
  if (snap_->status == SessionStatus::Error && s.error.empty()) s.error = snap_->message;
  if (pending_) {
    s.building = true;
    s.phase = "waiting";
  } else if (snap_->status == SessionStatus::Building) {
    s.building = true;
    s.phase = "slices";
    s.progress = float(snap_->progress);
  } else if (facets_) {
    s.building = true;
    s.phase = "facets";
    s.progress = 1;
  }
  return s;
}

void EngineAdapter::plan(SearchKind kind) {
  if (pending_) pushScene();
  running_ = false;
  try {
    session_.post({{"cmd", "set_param"}, {"name", "search"}, {"value", searchKindName(kind)}});
    session_.postPlan();
  } catch (const std::exception& e) {
    error_ = e.what();
  }
}

std::shared_ptr<const PlannedPath> EngineAdapter::path() const { return snap_->path; }

void EngineAdapter::step() {
  if (pending_) pushScene();
  running_ = false;
  if (!session_.busy()) session_.postStep();
}

void EngineAdapter::run() {
  if (pending_) pushScene();
  running_ = true;
  last_step_ = 0;
  if (speed <= 0) session_.postRun();
}

void EngineAdapter::pause() {
  running_ = false;
  session_.pause();
}

void EngineAdapter::reset() {
  running_ = false;
  session_.cancel();
  try {
    session_.reset();
  } catch (const std::exception& e) {
    error_ = e.what();
  }
  takeSnapshot();
}

std::string EngineAdapter::command(const nlohmann::json& cmd, double timeout_s) {
  running_ = false;
  std::string why;
  try {
    const CommandSpec& spec = commandOf(cmd);
    if (spec.lane == CommandLane::Immediate) {
      session_.execute(cmd);
      takeSnapshot();
      return "";
    }
    if (!waitIdle(timeout_s)) return "the engine stayed busy";  // hands over a pending edit too
    const uint64_t before = session_.snapshot()->version;
    session_.submit(cmd);
    if (!waitIdle(timeout_s)) {
      session_.pause();
      why = "\"" + spec.name + "\" did not finish in time";
    } else if (snap_->version != before && snap_->status == SessionStatus::Error) {
      why = snap_->message;
    }
  } catch (const std::exception& e) {
    why = e.what();
  }
  poll();
  return why;
}

void EngineAdapter::openCar(const std::string& path_or_name) {
  running_ = false;
  session_.cancel();
  session_.loadCarScene(path_or_name);  // throws before changing anything on bad input
  pending_ = false;                     // the pushing scene's edits do not follow it
  error_.clear();
  takeSnapshot();
}

void EngineAdapter::runCar() {
  running_ = false;
  error_.clear();
  session_.postRunCar();
  takeSnapshot();
}

} // namespace lcnp::ui
