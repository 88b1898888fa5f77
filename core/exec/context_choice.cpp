#include "core/exec/context_choice.h"

#include <algorithm>
#include <cmath>

namespace lcnp {

const char* contextChoiceName(ContextChoice c) { return c == ContextChoice::Random ? "random" : "nearest"; }
bool parseContextChoice(const std::string& s, ContextChoice& out) {
  if (s == "nearest") return out = ContextChoice::Nearest, true;
  if (s == "random") return out = ContextChoice::Random, true;
  return false;
}

const char* estimatorName(Estimator e) { return e == Estimator::KnowledgeSet ? "knowledge" : "plain"; }
bool parseEstimator(const std::string& s, Estimator& out) {
  if (s == "plain") return out = Estimator::Plain, true;
  if (s == "knowledge") return out = Estimator::KnowledgeSet, true;
  return false;
}

PossibleContexts possibleContexts(const OccupancyGrid& grid, const StateRegion& r) {
  PossibleContexts out;
  const GridSpec& sp = grid.spec;
  const Box2& w = sp.workspace;
  const double dx = sp.dx(), dy = sp.dy(), dt = sp.dtheta();
  const double hy = r.disc ? r.hx : r.hy;
  const int i0 = std::max(0, int(std::floor((r.centre.x - r.hx - w.xmin) / dx)));
  const int i1 = std::min(sp.nx - 1, int(std::floor((r.centre.x + r.hx - w.xmin) / dx)));
  const int j0 = std::max(0, int(std::floor((r.centre.y - hy - w.ymin) / dy)));
  const int j1 = std::min(sp.ny - 1, int(std::floor((r.centre.y + hy - w.ymin) / dy)));
  // Slices whose θ interval [kΔθ − Δθ/2, kΔθ + Δθ/2] meets [θ − hθ, θ + hθ]; all of them past half a turn.
  const int kc = sp.sliceOf(r.centre.theta);
  const int kr = std::min(sp.nt / 2, int(std::ceil(r.htheta / dt - 0.5 + 1e-9)));
  std::vector<int> slices;
  for (int dk = -kr; dk <= kr; ++dk) {
    int k = ((kc + dk) % sp.nt + sp.nt) % sp.nt;
    if (std::find(slices.begin(), slices.end(), k) == slices.end()) slices.push_back(k);
  }
  bool seen[64] = {};
  for (int k : slices)
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        Cell c{i, j, k};
        if (grid.occ[sp.index(c)]) continue;
        if (r.disc) {  // the cell's rectangle must meet the disc
          const double cx = w.xmin + i * dx, cy = w.ymin + j * dy;
          const double qx = std::clamp(r.centre.x, cx, cx + dx), qy = std::clamp(r.centre.y, cy, cy + dy);
          if (std::hypot(qx - r.centre.x, qy - r.centre.y) > r.hx) continue;
        }
        const uint8_t ctx = grid.context(c);
        if (seen[ctx]) continue;
        seen[ctx] = true;
        out.contexts.push_back(ctx);
        out.cells.push_back(c);
      }
  return out;
}

size_t pickUniform(size_t n, std::mt19937_64& rng) {
  return n <= 1 ? 0 : std::uniform_int_distribution<size_t>(0, n - 1)(rng);
}

StateRegion KnowledgeSet::interpretation(const Pose2& z, const ErrorModel& err) {
  StateRegion s;
  s.centre = z;
  s.hx = s.hy = err.position;
  s.htheta = err.theta;
  s.disc = false;  // the ball's bounding box: a box stays a box under the intersections
  return s;
}

void KnowledgeSet::reset(const Pose2& z, const ErrorModel& err) {
  k_ = interpretation(z, err);
  valid_ = true;
}

void KnowledgeSet::project(const Pose2& m, const ErrorModel& err, double slack) {
  if (!valid_) return;
  const double len = std::hypot(m.x, m.y);
  const double side = len * std::sin(err.push_direction);  // the push turned by up to the direction error
  k_.centre.x += m.x;
  k_.centre.y += m.y;
  k_.centre.theta = wrapTwoPi(k_.centre.theta + m.theta);
  k_.hx += slack * std::abs(m.x) + side;
  k_.hy += slack * std::abs(m.y) + side;
  k_.htheta = std::min(M_PI, k_.htheta + slack * std::abs(m.theta) + err.push_direction * 0.5 * std::abs(m.theta) + 1e-9);
}

bool KnowledgeSet::update(const Pose2& z, const ErrorModel& err) {
  if (!valid_) {
    reset(z, err);
    return true;
  }
  const StateRegion s = interpretation(z, err);
  auto cut = [](double c1, double h1, double c2, double h2, double& c, double& h) {
    const double lo = std::max(c1 - h1, c2 - h2), hi = std::min(c1 + h1, c2 + h2);
    if (lo > hi) return false;
    c = 0.5 * (lo + hi);
    h = 0.5 * (hi - lo);
    return true;
  };
  double cx, hx, cy, hy, ct, ht;
  // θ relative to the reading (the short way round), so the interval arithmetic does not see the wrap.
  const double rel = wrapPi(k_.centre.theta - z.theta);
  if (!cut(k_.centre.x, k_.hx, s.centre.x, s.hx, cx, hx) || !cut(k_.centre.y, k_.hy, s.centre.y, s.hy, cy, hy) ||
      !cut(rel, k_.htheta, 0.0, s.htheta, ct, ht)) {
    ++resets_;
    k_ = s;
    return false;
  }
  k_.centre = {cx, cy, wrapTwoPi(z.theta + ct)};
  k_.hx = hx;
  k_.hy = hy;
  k_.htheta = ht;
  return true;
}

} // namespace lcnp
