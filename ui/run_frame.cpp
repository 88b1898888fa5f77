#include "ui/run_frame.h"

#include <algorithm>
#include <cmath>

namespace lcnp::ui {

RunFrame liveFrame(const Snapshot& s) {
  RunFrame f;
  if (!s.has_run) return f;
  f.has = true;
  f.segment = s.segment;
  f.context = s.context;
  f.controller = s.controller;
  f.pushes = s.metrics.steps;
  f.cycle = s.metrics.cycles;
  f.target = s.target;
  f.sensed = s.sensed;
  f.true_pose = s.true_pose;
  f.cell = s.cell;
  f.push = s.push;
  f.outcome = s.outcome;
  f.trail = s.trail;
  f.sensed_trail = s.sensed_trail;
  return f;
}

RunFrame replayFrame(const std::vector<LogRecord>& log, int index) {
  RunFrame f;
  if (log.empty()) return f;
  index = std::clamp(index, 0, int(log.size()) - 1);
  const LogRecord& r = log[size_t(index)];
  f.has = true;
  f.replay = true;
  f.record = index;
  f.cycle = r.cycle;
  f.segment = r.segment;
  f.context = r.context;
  f.controller = r.controller;
  f.target = r.target;
  f.sensed = r.sensed;
  f.true_pose = r.true_pose;
  f.cell = r.cell;
  f.push = r.push;
  f.outcome = r.outcome;
  f.note = r.note;
  for (int i = 0; i <= index; ++i) {
    const LogRecord& q = log[size_t(i)];
    f.trail.push_back(q.true_pose.value_or(q.sensed));
    f.sensed_trail.push_back(q.sensed);
    if (q.push) ++f.pushes;
  }
  return f;
}

namespace {
// distance of p from segment a→b in (x, y, d_max·θ), as the engine measures deviation
double segmentDistance(const Pose2& p, const Pose2& a, const Pose2& b, double dm) {
  double sx = b.x - a.x, sy = b.y - a.y, st = dm * wrapPi(b.theta - a.theta);
  double px = p.x - a.x, py = p.y - a.y, pt = dm * wrapPi(p.theta - a.theta);
  double l2 = sx * sx + sy * sy + st * st;
  double u = l2 > 0 ? std::clamp((px * sx + py * sy + pt * st) / l2, 0.0, 1.0) : 0.0;
  return std::sqrt((px - u * sx) * (px - u * sx) + (py - u * sy) * (py - u * sy) + (pt - u * st) * (pt - u * st));
}
} // namespace

RunSeries runSeries(const std::vector<LogRecord>& log, const Pose2& goal, const PlannedPath* path, double d_max) {
  RunSeries s;
  s.deviation_from_path = path && path->found && path->waypoints.size() >= 2;
  int pushes = 0;
  for (const LogRecord& r : log) {
    const Pose2 p = r.true_pose.value_or(r.sensed);
    if (r.push) ++pushes;
    s.pushes.push_back(float(pushes));
    s.goal_mm.push_back(float(1000 * std::hypot(p.x - goal.x, p.y - goal.y)));
    double dev;
    if (s.deviation_from_path) {
      const auto& w = path->waypoints;
      const size_t a = std::min<size_t>(size_t(std::max(0, r.segment)), w.size() - 1);
      const size_t b = std::min<size_t>(a + 1, w.size() - 1);
      dev = segmentDistance(p, w[a], w[b], d_max);
    } else {
      dev = std::hypot(p.x - r.target.x, p.y - r.target.y);
    }
    s.deviation_mm.push_back(float(1000 * dev));
  }
  return s;
}

} // namespace lcnp::ui
