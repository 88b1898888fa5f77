#include "core/control/table.h"

#include <nanoflann.hpp>

#include <cmath>
#include <limits>

namespace lcnp {

const char* metricName(InversionMetric m) { return m == InversionMetric::Split ? "split" : "euclidean"; }
bool parseMetric(const std::string& s, InversionMetric& out) {
  if (s == "euclidean") { out = InversionMetric::Euclidean; return true; }
  if (s == "split") { out = InversionMetric::Split; return true; }
  return false;
}

// nanoflann over a copy of the entries' normalized points (the index owns its data, so the table
// can move without dangling references).
struct ForwardTable::KdIndex {
  struct Cloud {
    std::vector<std::array<double, 3>> pts;
    size_t kdtree_get_point_count() const { return pts.size(); }
    double kdtree_get_pt(size_t i, size_t d) const { return pts[i][d]; }
    template <class B> bool kdtree_get_bbox(B&) const { return false; }
  };
  using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Cloud>, Cloud, 3, size_t>;
  Cloud cloud;
  std::unique_ptr<Tree> tree;
  explicit KdIndex(std::vector<std::array<double, 3>> p) {
    cloud.pts = std::move(p);
    tree = std::make_unique<Tree>(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(8));
    tree->buildIndex();
  }
};

ForwardTable::ForwardTable(double d_max, size_t kd_threshold) : d_max_(d_max), kd_threshold_(kd_threshold) {}
ForwardTable::~ForwardTable() = default;
ForwardTable::ForwardTable(ForwardTable&&) noexcept = default;
ForwardTable& ForwardTable::operator=(ForwardTable&&) noexcept = default;

void ForwardTable::add(int action, const Pose2& delta) {
  TableEntry e;
  e.action = action;
  e.delta = delta;
  entries_.push_back(e);
  stale_ = true;
}

void ForwardTable::finalize() {
  kd_.reset();
  if (entries_.size() > kd_threshold_) {
    std::vector<std::array<double, 3>> pts;
    pts.reserve(entries_.size());
    for (const TableEntry& e : entries_) pts.push_back(point(e.delta));
    kd_ = std::make_unique<KdIndex>(std::move(pts));
  }
  stale_ = false;
}

double ForwardTable::distance(const Pose2& a, const Pose2& b, InversionMetric m) const {
  double dx = a.x - b.x, dy = a.y - b.y, dt = d_max_ * (a.theta - b.theta);
  if (m == InversionMetric::Split) return std::hypot(dx, dy) + std::abs(dt);
  return std::sqrt(dx * dx + dy * dy + dt * dt);
}

int ForwardTable::nearestLinear(const Pose2& desired, InversionMetric m, const SelectionFilter& f) const {
  int best = -1;
  double bd = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < entries_.size(); ++i) {
    if (!f.allowed(entries_[i])) continue;
    double d = distance(desired, entries_[i].delta, m);
    if (d < bd) { bd = d; best = int(i); }
  }
  return preferProven(desired, m, f, best, nullptr);
}

int ForwardTable::preferProven(const Pose2& desired, InversionMetric m, const SelectionFilter& f, int best,
                               const std::vector<size_t>* candidates) const {
  if (best < 0 || f.same_motion < 0) return best;
  const double limit = distance(desired, entries_[best].delta, m) + f.same_motion;
  auto score = [&](const TableEntry& e) { return (e.successes + 1.0) / (e.uses + 2.0); };
  // Highest score; among equal scores the nearer, then the lower index (so a table without
  // statistics keeps its nearest entry, and the scan and the k-d tree agree on exact ties).
  int pick = best;
  double ps = score(entries_[best]), pd = distance(desired, entries_[best].delta, m);
  auto consider = [&](size_t i) {
    const TableEntry& e = entries_[i];
    if (int(i) == pick || !f.allowed(e)) return;
    double d = distance(desired, e.delta, m);
    if (d > limit) return;
    double s = score(e);
    if (s > ps || (s == ps && (d < pd || (d == pd && int(i) < pick)))) { pick = int(i); ps = s; pd = d; }
  };
  if (candidates) for (size_t i : *candidates) consider(i);
  else for (size_t i = 0; i < entries_.size(); ++i) consider(i);
  return pick;
}

int ForwardTable::nearest(const Pose2& desired, InversionMetric m, const SelectionFilter& f) {
  if (stale_) finalize();
  if (!kd_) return nearestLinear(desired, m, f);
  auto q = point(desired);
  // Euclidean nearest allowed entry: the k nearest, widening until one is allowed.
  int eu = -1;
  for (size_t want = 8;; want *= 4) {
    size_t k = std::min(want, entries_.size());
    std::vector<size_t> idx(k);
    std::vector<double> d2(k);
    size_t got = kd_->tree->knnSearch(q.data(), k, idx.data(), d2.data());
    for (size_t n = 0; n < got && eu < 0; ++n)
      if (f.allowed(entries_[idx[n]])) eu = int(idx[n]);
    if (eu >= 0 || k == entries_.size()) break;
  }
  if (eu < 0) return eu;
  // Entries within `limit` in either metric lie within euclidean radius `limit` (split ≥ euclidean).
  auto within = [&](double limit) {
    std::vector<std::pair<size_t, double>> hits;
    kd_->tree->radiusSearch(q.data(), limit * limit * (1 + 1e-12) + 1e-30, hits, nanoflann::SearchParams(32, 0, false));
    std::vector<size_t> idx;
    idx.reserve(hits.size());
    for (auto& h : hits) idx.push_back(h.first);
    return idx;
  };
  auto proven = [&](int b) {
    if (f.same_motion < 0) return b;
    std::vector<size_t> c = within(distance(desired, entries_[b].delta, m) + f.same_motion);
    return preferProven(desired, m, f, b, &c);
  };
  if (m == InversionMetric::Euclidean) return proven(eu);
  // Split ≥ euclidean: every entry nearer than s1 in the split metric lies within euclidean radius s1.
  double s1 = distance(desired, entries_[eu].delta, m);
  std::vector<std::pair<size_t, double>> hits;
  kd_->tree->radiusSearch(q.data(), s1 * s1 * (1 + 1e-12) + 1e-30, hits, nanoflann::SearchParams(32, 0, false));
  int best = eu;
  double bd = s1;
  for (auto& [i, d2] : hits) {
    if (!f.allowed(entries_[i])) continue;
    double d = distance(desired, entries_[i].delta, m);
    if (d < bd || (d == bd && int(i) < best)) { bd = d; best = int(i); }
  }
  return proven(best);
}

Selection ForwardTable::select(const Pose2& desired, InversionMetric m, const SelectionFilter& f, double min_gain) {
  Selection s;
  s.null_cost = distance(desired, Pose2{}, m);
  s.cost = s.null_cost;
  int e = nearest(desired, m, f);
  if (e < 0) return s;
  double c = distance(desired, entries_[e].delta, m);
  if (c < s.null_cost * (1.0 - min_gain)) {
    s.entry = e;
    s.cost = c;
  }
  return s;
}

void ForwardTable::recordOutcome(int entry, bool success) {
  if (entry < 0 || entry >= int(entries_.size())) return;
  ++entries_[entry].uses;
  if (success) ++entries_[entry].successes;
}

} // namespace lcnp
