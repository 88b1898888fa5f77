#include "core/point/point_domain.h"

#include <algorithm>
#include <cmath>

namespace lcnp {

bool PointScene::blocked(LatticePoint p) const {
  if (p.x < xmin || p.x > xmax || p.y > ymax || p.y < -hole_depth - 2) return true;
  if (p.y >= 1) return false;
  const bool in_hole_column = p.x >= 0 && p.x < hole_width;
  return !(in_hole_column && p.y >= 1 - hole_depth);
}

std::vector<std::array<double, 2>> PointScene::outline() const {
  const double top = 0.5, bottom = 0.5 - hole_depth, base = -hole_depth - 1.5;
  return {{xmin - 0.5, top}, {-0.5, top}, {-0.5, bottom}, {hole_width - 0.5, bottom}, {hole_width - 0.5, top},
          {xmax + 0.5, top}, {xmax + 0.5, base}, {xmin - 0.5, base}};
}

uint8_t pointContext(const PointScene& s, LatticePoint p) {
  uint8_t c = 0;
  if (s.blocked({p.x + 1, p.y})) c |= kPointPlusX;
  if (s.blocked({p.x - 1, p.y})) c |= kPointMinusX;
  if (s.blocked({p.x, p.y + 1})) c |= kPointPlusY;
  if (s.blocked({p.x, p.y - 1})) c |= kPointMinusY;
  return c;
}

std::vector<uint8_t> localContexts(const PointScene& s, LatticePoint p) {
  std::vector<uint8_t> out{pointContext(s, p)};
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      LatticePoint q{p.x + dx, p.y + dy};
      if ((dx == 0 && dy == 0) || s.blocked(q)) continue;
      const uint8_t c = pointContext(s, q);
      if (std::find(out.begin(), out.end(), c) == out.end()) out.push_back(c);
    }
  return out;
}

LatticePoint actionMove(int k) {
  static const LatticePoint m[8] = {{1, 0}, {1, 1}, {0, 1}, {-1, 1}, {-1, 0}, {-1, -1}, {0, -1}, {1, -1}};
  return m[((k % 8) + 8) % 8];
}

int controlMap0(double ex, double ey) {
  if (ex == 0 && ey == 0) return -1;
  double k = std::atan2(ey, ex);  // ArcTan2Pi: [0, 2π)
  if (k < 0) k += 2 * M_PI;
  return int(std::floor((k + M_PI / 8) * 4 / M_PI)) % 8;
}

int controlMapFor(uint8_t context, double ex, double ey) {
  // Fig. 1-15 for the floor (−y): "if e_y < 0: a_0 if e_x > 0 else a_4"; the same for every wall.
  if ((context & kPointMinusY) && ey < 0) ey = 0;
  if ((context & kPointPlusY) && ey > 0) ey = 0;
  if ((context & kPointMinusX) && ex < 0) ex = 0;
  if ((context & kPointPlusX) && ex > 0) ex = 0;
  return controlMap0(ex, ey);
}

const char* pointMethodName(PointMethod m) { return m == PointMethod::Lcnp ? "lcnp" : "plain_map"; }

PointRun runPoint(const PointScene& scene, const PointRunOptions& opt) {
  std::mt19937_64 rng(opt.seed * 0x9e3779b97f4a7c15ULL + 12345);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  PointRun r;
  // The start: uniform over the free lattice points within start_radius of the nominal start.
  std::vector<LatticePoint> starts;
  for (int dy = -scene.start_radius; dy <= scene.start_radius; ++dy)
    for (int dx = -scene.start_radius; dx <= scene.start_radius; ++dx) {
      LatticePoint q{scene.start.x + dx, scene.start.y + dy};
      if (dx * dx + dy * dy <= scene.start_radius * scene.start_radius && !scene.blocked(q)) starts.push_back(q);
    }
  if (starts.empty()) starts.push_back(scene.start);
  LatticePoint p = starts[std::uniform_int_distribution<size_t>(0, starts.size() - 1)(rng)];
  r.start = p;
  r.trail.push_back(p);
  const LatticePoint way[2] = {scene.holeTop(), scene.goal()};
  int seg = 0;
  for (; r.steps < opt.max_steps;) {
    // Sense: x with the error, y exact (§1.2.2).
    const double zx = p.x + opt.errors.position_error * (2 * unit(rng) - 1);
    const int zy = p.y;
    if (zy <= scene.goal().y) {  // only the hole's bottom is that low, and y is exact
      r.success = scene.inGoal(p);
      if (!r.success) r.failure = "terminated at the hole's depth outside the goal";
      return r;
    }
    // The first waypoint is passed once sensed there, or once below the floor (in the hole).
    if (seg == 0 && ((zy <= way[0].y && std::abs(zx - way[0].x) <= opt.eps_x) || zy < way[0].y)) seg = 1;
    const double ex = way[seg].x - zx, ey = double(way[seg].y - zy);
    int a;
    if (opt.method == PointMethod::PlainMap) {
      a = controlMap0(ex, ey);
    } else {
      const uint8_t truth = pointContext(scene, p);
      uint8_t ctx = truth;
      if (opt.errors.context_error) {
        const std::vector<uint8_t> local = localContexts(scene, p);
        if (local.size() > 1) ++r.contexts_possible_gt1;
        ctx = local[std::uniform_int_distribution<size_t>(0, local.size() - 1)(rng)];
      }
      if (ctx != truth) ++r.context_errors;
      if (std::find(r.contexts_seen.begin(), r.contexts_seen.end(), ctx) == r.contexts_seen.end()) r.contexts_seen.push_back(ctx);
      a = ctx == 0 ? controlMap0(ex, ey) : controlMapFor(ctx, ex, ey);
    }
    ++r.steps;
    if (a < 0) {
      ++r.null_actions;
      r.trail.push_back(p);
      continue;
    }
    if (unit(rng) < opt.errors.control_error) a += unit(rng) < 0.5 ? -1 : 1;
    const LatticePoint m = actionMove(a);
    const LatticePoint q{p.x + m.x, p.y + m.y};
    if (scene.blocked(q))
      ++r.blocked_moves;
    else
      p = q;
    r.trail.push_back(p);
  }
  r.success = false;
  r.failure = "not in the hole after " + std::to_string(opt.max_steps) + " steps";
  return r;
}

std::vector<PointRun> runPointSeeds(const PointScene& scene, PointRunOptions opt, int seeds) {
  std::vector<PointRun> out;
  for (int s = 1; s <= seeds; ++s) {
    opt.seed = uint64_t(s);
    out.push_back(runPoint(scene, opt));
  }
  return out;
}

PointSummary summarizePointRuns(const std::vector<PointRun>& runs) {
  PointSummary s;
  s.runs = int(runs.size());
  std::vector<double> ok;
  for (const PointRun& r : runs) {
    s.successes += r.success;
    s.mean_steps += r.steps;
    if (r.success) ok.push_back(r.steps);
  }
  if (s.runs) s.mean_steps /= s.runs;
  if (!ok.empty()) {
    std::sort(ok.begin(), ok.end());
    const size_t n = ok.size();
    s.median_steps_success = n % 2 ? ok[n / 2] : 0.5 * (ok[n / 2 - 1] + ok[n / 2]);
  }
  return s;
}

nlohmann::json toJson(const PointScene& s) {
  return {{"xmin", s.xmin}, {"xmax", s.xmax}, {"ymax", s.ymax}, {"hole_width", s.hole_width},
          {"hole_depth", s.hole_depth}, {"start", {s.start.x, s.start.y}}, {"start_radius", s.start_radius}};
}

nlohmann::json toJson(const PointRun& r, bool with_trail) {
  nlohmann::json ctx = nlohmann::json::array();
  for (uint8_t c : r.contexts_seen) ctx.push_back(int(c));
  nlohmann::json j = {{"success", r.success},       {"steps", r.steps},
                      {"blocked_moves", r.blocked_moves}, {"null_actions", r.null_actions},
                      {"context_errors", r.context_errors}, {"ambiguous_cycles", r.contexts_possible_gt1},
                      {"start", {r.start.x, r.start.y}}, {"contexts", ctx},
                      {"failure", r.failure.empty() ? nlohmann::json() : nlohmann::json(r.failure)}};
  if (with_trail) {
    nlohmann::json t = nlohmann::json::array();
    for (LatticePoint p : r.trail) t.push_back({p.x, p.y});
    j["trail"] = t;
  }
  return j;
}

nlohmann::json toJson(const PointSummary& s) {
  return {{"runs", s.runs}, {"successes", s.successes}, {"success_rate", s.successRate()},
          {"mean_steps", s.mean_steps}, {"median_steps_success", s.median_steps_success}};
}

} // namespace lcnp
