#include "core/arm/controller.h"
#include "core/arm/ik.h"

#include <cmath>
#include <stdexcept>

namespace lcnp {

TrajectoryController::TrajectoryController(PumaModel model, const Joints& start, JointRates rates, double rate_hz)
    : model_(std::move(model)), rates_(rates), rate_hz_(rate_hz), tail_(start), hold_(start) {
  if (auto p = ratesProblem(rates_)) throw std::invalid_argument("TrajectoryController: " + *p);
  if (!(std::isfinite(rate_hz) && rate_hz > 0)) throw std::invalid_argument("TrajectoryController: rate must be positive");
  if (!start.allFinite() || !withinLimits(model_, start, 1e-9))
    throw std::invalid_argument("TrajectoryController: start joints outside the joint limits");
  last_.setpoint.q = start;
}

std::optional<std::string> TrajectoryController::enqueue(const JointCommand& c) {
  if (!c.target.allFinite()) return "target joints must be finite";
  if (!(c.speed > 0 && c.speed <= 1)) return "speed must lie in (0, 1]";
  if (int j = firstJointOutsideLimits(model_, c.target, 1e-9); j >= 0)
    return "joint " + std::to_string(j + 1) + " target " + std::to_string(c.target[j]) + " rad is outside its travel [" +
           std::to_string(model_.links[j].qmin) + ", " + std::to_string(model_.links[j].qmax) + "]";
  JointRates r = rates_;
  r.vmax *= c.speed;
  r.amax *= c.speed * c.speed;  // same shape, slower: time scales by 1/speed
  std::lock_guard lk(mu_);
  queue_.push_back(planSegment(tail_, c.target, c.interp, r));
  tail_ = c.target;
  return std::nullopt;
}

std::optional<std::string> TrajectoryController::enqueue(const JointTrajectory& tr) {
  if (tr.segments.empty()) return std::nullopt;
  for (const JointSegment& s : tr.segments) {
    if (int j = firstJointOutsideLimits(model_, s.q1, 1e-9); j >= 0)
      return "segment ends with joint " + std::to_string(j + 1) + " outside its travel";
    const RateUse u = rateUse(JointTrajectory{{s}}, rates_, std::max(1e-3, s.duration() / 200));
    if (u.velocity > 1 + 1e-6 || u.acceleration > 1 + 1e-6) return "segment exceeds the controller's joint rates";
  }
  std::lock_guard lk(mu_);
  if ((tr.start() - tail_).cwiseAbs().maxCoeff() > 1e-9) return "trajectory does not start where the queue ends";
  for (const JointSegment& s : tr.segments) queue_.push_back(s);
  tail_ = tr.end();
  return std::nullopt;
}

void TrajectoryController::clearQueue() {
  std::lock_guard lk(mu_);
  queue_.clear();
  tail_ = active_ ? active_->q1 : hold_;
  if (!active_) idle_cv_.notify_all();
}

void TrajectoryController::abort() {
  std::lock_guard lk(mu_);
  queue_.clear();
  active_.reset();
  hold_ = last_.setpoint.q;
  tail_ = hold_;
  idle_cv_.notify_all();
}

ControllerState TrajectoryController::tick(double now) {
  std::lock_guard lk(mu_);
  // Finish segments whose time is up; the next one starts where the previous ended in time, so a
  // queue of segments plays without gaps whatever the tick phase.
  while (active_ && now >= active_start_ + active_->duration()) {
    const double end = active_start_ + active_->duration();
    hold_ = active_->q1;
    active_.reset();
    if (!queue_.empty()) {
      active_ = queue_.front();
      queue_.pop_front();
      active_start_ = end;
    }
  }
  if (!active_ && !queue_.empty()) {  // idle until now: start at this tick
    active_ = queue_.front();
    queue_.pop_front();
    active_start_ = now;
  }
  ControllerState st;
  st.time = now;
  st.ticks = last_.ticks + 1;
  if (active_) {
    st.setpoint = active_->sample(now - active_start_);
    st.moving = true;
  } else {
    st.setpoint.q = hold_;
  }
  st.queued = queue_.size();
  last_ = st;
  if (!active_ && queue_.empty()) idle_cv_.notify_all();
  return st;
}

ControllerState TrajectoryController::last() const {
  std::lock_guard lk(mu_);
  return last_;
}

bool TrajectoryController::idle() const {
  std::lock_guard lk(mu_);
  return !active_ && queue_.empty();
}

bool TrajectoryController::waitIdle(std::chrono::milliseconds timeout) const {
  std::unique_lock lk(mu_);
  return idle_cv_.wait_for(lk, timeout, [&] { return !active_ && queue_.empty(); });
}

Joints TrajectoryController::queuedTarget() const {
  std::lock_guard lk(mu_);
  return tail_;
}

// ---- real-time thread ----------------------------------------------------------------------------

TickStats tickStats(const std::vector<double>& t, double nominal) {
  TickStats s;
  s.ticks = t.size();
  if (t.size() < 2) return s;
  const size_t n = t.size() - 1;
  double sum = 0, sum2 = 0;
  s.min_period = INFINITY;
  s.max_period = 0;
  for (size_t i = 1; i < t.size(); ++i) {
    const double p = t[i] - t[i - 1];
    sum += p;
    sum2 += p * p;
    s.min_period = std::min(s.min_period, p);
    s.max_period = std::max(s.max_period, p);
    s.max_abs_error = std::max(s.max_abs_error, std::abs(p - nominal));
  }
  s.mean_period = sum / n;
  s.stddev = std::sqrt(std::max(0.0, sum2 / n - s.mean_period * s.mean_period));
  return s;
}

ControllerThread::ControllerThread(TrajectoryController& c, Sink sink) : ctl_(c), sink_(std::move(sink)) {}

ControllerThread::~ControllerThread() { stop(); }

void ControllerThread::start() {
  if (running_.exchange(true)) return;
  {
    std::lock_guard lk(mu_);
    times_.clear();
  }
  th_ = std::thread([this] { loop(); });
}

void ControllerThread::stop() {
  running_ = false;
  if (th_.joinable()) th_.join();
}

void ControllerThread::loop() {
  using clock = std::chrono::steady_clock;
  const auto period = std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(ctl_.period()));
  const auto t0 = clock::now();
  auto next = t0;
  while (running_) {
    std::this_thread::sleep_until(next);
    const double now = std::chrono::duration<double>(clock::now() - t0).count();
    const ControllerState st = ctl_.tick(now);
    {
      std::lock_guard lk(mu_);
      if (times_.size() < 100000) times_.push_back(now);
    }
    if (sink_) sink_(st);
    next += period;
    // After an overrun (a stalled sink), skip the missed deadlines rather than bursting to catch up.
    const auto late = clock::now();
    if (late > next) next += ((late - next) / period + 1) * period;
  }
}

TickStats ControllerThread::stats() const {
  std::lock_guard lk(mu_);
  return tickStats(times_, ctl_.period());
}

} // namespace lcnp
