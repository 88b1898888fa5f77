// k–δ sequence tables: enumeration with merging of equal outcomes, coverage of neighbouring cells.
#include "core/car/sequences.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <numeric>
#include <tuple>

namespace lcnp {

namespace {

using Bin = std::tuple<long, long, long>;

Bin binOf(const Pose2& d, double qxy, double qt) {
  return {std::lround(d.x / qxy), std::lround(d.y / qxy), std::lround(wrapPi(d.theta) / qt)};
}

bool better(const ActionSequence& a, const ActionSequence& b) {
  if (a.reversals != b.reversals) return a.reversals < b.reversals;
  if (std::abs(a.length - b.length) > 1e-9) return a.length < b.length;
  return a.actions.size() < b.actions.size();
}

double metricScale(const CarParams& car) { return car.minTurnRadius(); }

} // namespace

double chooseDelta(const CarParams& car, double cell_xy, double cell_theta) {
  const double s = std::max(std::sqrt(2.0) * cell_xy, car.minTurnRadius() * cell_theta);
  return s / car.v_max;
}

SequenceTable buildSequenceTable(const CarParams& car, int k, double delta_t, int rmax, double cell_xy,
                                 double cell_theta) {
  SequenceTable t;
  t.car = car;
  t.actions = carActions(car);
  t.delta_t = delta_t;
  t.k = k;
  t.rmax = rmax;
  const double qxy = 0.5 * cell_xy, qt = 0.5 * cell_theta;
  // Frontier states are merged by (outcome bin, last direction, reversals) so that extensions keep the
  // choices that matter; the table itself merges by outcome bin only.
  std::vector<ActionSequence> frontier{ActionSequence{}};
  std::map<Bin, ActionSequence> table;
  const Bin origin{0, 0, 0};
  for (int depth = 1; depth <= k; ++depth) {
    std::map<std::tuple<long, long, long, int, int>, ActionSequence> next;
    for (const ActionSequence& s : frontier) {
      for (size_t ai = 0; ai < t.actions.size(); ++ai) {
        const CarAction& a = t.actions[ai];
        const int dir = a.v > 0 ? 1 : -1;
        ActionSequence n = s;
        if (!s.actions.empty() && dir != s.last_dir) ++n.reversals;
        if (n.reversals > rmax) continue;
        if (s.actions.empty()) n.first_dir = dir;
        n.last_dir = dir;
        n.actions.push_back(uint8_t(ai));
        n.delta = integrateArc(s.delta, a, car.wheelbase, delta_t);
        n.length = s.length + std::abs(a.v) * delta_t;
        ++t.raw_count;
        auto [bx, by, bt] = binOf(n.delta, qxy, qt);
        auto key = std::make_tuple(bx, by, bt, n.last_dir, n.reversals);
        auto it = next.find(key);
        if (it == next.end() || better(n, it->second)) next[key] = n;
      }
    }
    frontier.clear();
    for (auto& [key, s] : next) {
      frontier.push_back(s);
      Bin b = binOf(s.delta, qxy, qt);
      if (b == origin) continue;  // no motion worth a table entry
      auto it = table.find(b);
      if (it == table.end() || better(s, it->second)) table[b] = s;
    }
  }
  for (auto& [b, s] : table) {
    ActionSequence e = s;
    e.delta.theta = wrapPi(e.delta.theta);
    t.seqs.push_back(std::move(e));
  }
  t.forward = std::make_shared<ForwardTable>(metricScale(car));
  for (size_t i = 0; i < t.seqs.size(); ++i) t.forward->add(int(i), t.seqs[i].delta);
  t.forward->finalize();
  t.coverage = neighbourCoverage(t.seqs, cell_xy, cell_theta);
  return t;
}

int neighbourCoverage(const std::vector<ActionSequence>& seqs, double cell_xy, double cell_theta) {
  bool hit[3][3][3] = {};
  for (const ActionSequence& s : seqs) {
    long a = std::lround(s.delta.x / cell_xy), b = std::lround(s.delta.y / cell_xy),
         c = std::lround(wrapPi(s.delta.theta) / cell_theta);
    if (std::abs(a) <= 1 && std::abs(b) <= 1 && std::abs(c) <= 1 && (a || b || c)) hit[a + 1][b + 1][c + 1] = true;
  }
  int n = 0;
  for (auto& p : hit)
    for (auto& q : p)
      for (bool h : q) n += h;
  return n;
}

SequenceTable chooseSequenceTable(const CarParams& car, const SequenceSpec& spec) {
  const double dt = spec.delta_t > 0 ? spec.delta_t : chooseDelta(car, spec.cell_xy, spec.cell_theta);
  SequenceTable best;
  for (int k = 1; k <= std::max(1, spec.kmax); ++k) {
    SequenceTable t = buildSequenceTable(car, k, dt, spec.rmax, spec.cell_xy, spec.cell_theta);
    if (k == 1 || t.coverage > best.coverage) best = std::move(t);
  }
  return best;
}

SequenceTable plainActionTable(const CarParams& car, double delta_t) {
  SequenceTable t;
  t.car = car;
  t.actions = carActions(car);
  t.delta_t = delta_t;
  t.k = 1;
  t.rmax = 0;
  t.forward = std::make_shared<ForwardTable>(metricScale(car));
  for (size_t ai = 0; ai < t.actions.size(); ++ai) {
    ActionSequence s;
    s.actions = {uint8_t(ai)};
    s.first_dir = s.last_dir = t.actions[ai].v > 0 ? 1 : -1;
    s.delta = integrateArc(Pose2{}, t.actions[ai], car.wheelbase, delta_t);
    s.length = std::abs(t.actions[ai].v) * delta_t;
    t.forward->add(int(ai), s.delta);
    t.seqs.push_back(s);
  }
  t.raw_count = t.seqs.size();
  t.forward->finalize();
  return t;
}

std::shared_ptr<const SequenceTable> sharedSequenceTable(const CarParams& car, const SequenceSpec& spec) {
  using Key = std::array<double, 11>;
  const Key key{car.length,    car.width,      car.wheelbase,  car.rear_overhang, car.v_max,  car.phi_max,
                spec.cell_xy,  spec.cell_theta, double(spec.rmax), double(spec.kmax), spec.delta_t};
  static std::mutex mu;
  static std::map<Key, std::shared_ptr<const SequenceTable>> cache;
  std::lock_guard<std::mutex> lock(mu);  // held while building: two sessions asking at once build it once
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  if (cache.size() >= 32) cache.clear();  // a bound on memory for sessions that try many cars
  auto t = std::make_shared<const SequenceTable>(chooseSequenceTable(car, spec));
  cache[key] = t;
  return t;
}

int SequenceTable::invert(const Pose2& desired) const {
  if (!forward || seqs.empty()) return -1;
  return forward->nearest(desired, InversionMetric::Euclidean);
}

std::vector<int> SequenceTable::ranked(const Pose2& desired) const {
  std::vector<int> idx(seqs.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::vector<double> d(seqs.size());
  for (size_t i = 0; i < seqs.size(); ++i) d[i] = forward->distance(desired, seqs[i].delta, InversionMetric::Euclidean);
  std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) { return d[a] < d[b]; });
  return idx;
}

std::vector<Pose2> sequencePoses(const SequenceTable& t, const ActionSequence& s, const Pose2& q) {
  std::vector<Pose2> out;
  Pose2 p = q;
  for (uint8_t ai : s.actions) {
    p = integrateArc(p, t.actions[ai], t.car.wheelbase, t.delta_t);
    out.push_back(p);
  }
  return out;
}

} // namespace lcnp
