// Backchaining from the goal set over 2+1D cells with exact representative poses (§3.3.2, §4.3.1).
#include "core/car/backchain.h"

#include <chrono>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <cmath>
#include <queue>

namespace lcnp {

namespace {

struct Node {
  Pose2 pose;
  double g = 0;
  int parent = -1;  // the node this one's sequence leads to (towards the goal)
  int seq = -1;     // sequence from this node's pose to the parent's pose
  int dir = 2;      // sign of v of the first action of the suffix path: 0 forwards, 1 backwards, 2 none yet
  int rev = 0;      // reversals along the suffix path
  bool closed = false;
  uint64_t key = 0;
};

struct CellGrid {
  Box2 ws;
  double cxy, ct;
  long nx, ny, nt;
  bool cellOf(const Pose2& p, long& i, long& j, long& k) const {
    if (!ws.contains({p.x, p.y})) return false;
    i = std::min(nx - 1, long((p.x - ws.xmin) / cxy));
    j = std::min(ny - 1, long((p.y - ws.ymin) / cxy));
    k = std::lround(wrapTwoPi(p.theta) / ct) % nt;
    return true;
  }
};

/// Obstacle-aware distance from the start for the reference point alone (8-connected Dijkstra over
/// cells). A cell is blocked only where no heading fits: an obstacle or the workspace edge lies
/// within the disk that the car covers at every heading (radius min(rear overhang, width/2) around the
/// rear axle), less half a cell diagonal, so the distance never overestimates.
struct HolonomicField {
  Box2 ws;
  double c = 0.3;
  long nx = 0, ny = 0;
  std::vector<double> dist;
  double at(const Pose2& p) const {
    long i = long((p.x - ws.xmin) / c), j = long((p.y - ws.ymin) / c);
    if (i < 0 || j < 0 || i >= nx || j >= ny) return 0;
    double d = dist[size_t(j * nx + i)];
    return std::isfinite(d) ? std::max(0.0, d - 1.5 * c) : 0.0;
  }
};

HolonomicField holonomicField(const CarCollider& col, const Pose2& start, double cell) {
  HolonomicField f;
  f.ws = col.workspace();
  f.c = cell;
  f.nx = long(std::ceil((f.ws.xmax - f.ws.xmin) / cell));
  f.ny = long(std::ceil((f.ws.ymax - f.ws.ymin) / cell));
  const size_t n = size_t(f.nx * f.ny);
  f.dist.assign(n, std::numeric_limits<double>::infinity());
  const double r = std::min(col.car().rear_overhang, 0.5 * col.car().width) - 0.5 * std::sqrt(2.0) * cell;
  std::vector<uint8_t> blocked(n, 0);
  if (r > 0) {
    for (long j = 0; j < f.ny; ++j)
      for (long i = 0; i < f.nx; ++i) {
        Vec2 p{f.ws.xmin + (i + 0.5) * cell, f.ws.ymin + (j + 0.5) * cell};
        bool b = p.x - f.ws.xmin < r || f.ws.xmax - p.x < r || p.y - f.ws.ymin < r || f.ws.ymax - p.y < r;
        for (const Polygon& o : col.obstacles()) {
          if (b) break;
          if (pointInPolygon(o, p)) { b = true; break; }
          auto near = [&](const Loop& l) {
            for (size_t e = 0; e < l.size(); ++e)
              if (pointSegmentDistance(p, l[e], l[(e + 1) % l.size()]) < r) return true;
            return false;
          };
          b = near(o.outer);
          for (const Loop& hl : o.holes) b = b || near(hl);
        }
        blocked[size_t(j * f.nx + i)] = b;
      }
  }
  long si = long((start.x - f.ws.xmin) / cell), sj = long((start.y - f.ws.ymin) / cell);
  if (si < 0 || sj < 0 || si >= f.nx || sj >= f.ny) return f;
  using Item = std::pair<double, size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> q;
  const size_t s0 = size_t(sj * f.nx + si);
  f.dist[s0] = 0;
  q.push({0, s0});
  while (!q.empty()) {
    auto [d, u] = q.top();
    q.pop();
    if (d > f.dist[u]) continue;
    const long ui = long(u) % f.nx, uj = long(u) / f.nx;
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) {
        if (!di && !dj) continue;
        const long vi = ui + di, vj = uj + dj;
        if (vi < 0 || vj < 0 || vi >= f.nx || vj >= f.ny) continue;
        const size_t v = size_t(vj * f.nx + vi);
        if (blocked[v]) continue;
        const double nd = d + cell * ((di && dj) ? std::sqrt(2.0) : 1.0);
        if (nd < f.dist[v]) {
          f.dist[v] = nd;
          q.push({nd, v});
        }
      }
  }
  return f;
}

/// Free-space cost of the table (the obstacles left out): D(r) = cheapest way to drive from the origin
/// to the relative pose r with the table's sequences, over cells of the planner's size within
/// ±half_width. It depends on the car, the table and the cells only, not on the scene, so it is built
/// once per table and kept (like the table itself).
struct FreeSpaceCost {
  double c = 0.3, ct = 0.1;
  long n = 0, nt = 60, half = 0;
  std::vector<float> d;
  double at(const Pose2& r) const {
    const long i = std::lround(r.x / c) + half, j = std::lround(r.y / c) + half;
    if (i < 0 || j < 0 || i >= n || j >= n) return 0;
    const long k = std::lround(wrapTwoPi(r.theta) / ct) % nt;
    const float v = d[size_t((k * n + j) * n + i)];
    return std::isfinite(v) ? double(v) : 0.0;
  }
};

std::shared_ptr<const FreeSpaceCost> buildFreeSpaceCost(const SequenceTable& t, double cell, double cell_theta,
                                                        double backward_factor, double half_width) {
  auto f = std::make_shared<FreeSpaceCost>();
  f->c = cell;
  f->nt = std::max(1L, std::lround(kTwoPi / cell_theta));
  f->ct = kTwoPi / double(f->nt);
  f->half = long(std::ceil(half_width / cell));
  f->n = 2 * f->half + 1;
  const long n = f->n, nt = f->nt;
  f->d.assign(size_t(n * n * nt), std::numeric_limits<float>::infinity());
  // per slice and sequence: the cell offset of the successor x = c ⊕ Δ of a cell centre c
  struct Edge { long di, dj, k2; float cost; };
  std::vector<std::vector<Edge>> edges(static_cast<size_t>(nt));
  for (long k = 0; k < nt; ++k) {
    const Pose2 c{0, 0, k * f->ct};
    for (const ActionSequence& s : t.seqs) {
      const Pose2 x = compose(c, s.delta);
      double cost = 0;
      for (uint8_t a : s.actions) cost += std::abs(t.actions[a].v) * t.delta_t * (t.actions[a].v < 0 ? backward_factor : 1.0);
      edges[size_t(k)].push_back({std::lround(x.x / cell), std::lround(x.y / cell),
                                  std::lround(wrapTwoPi(x.theta) / f->ct) % nt, float(cost)});
    }
  }
  using Item = std::pair<float, size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> q;
  const size_t o = size_t((0 * n + f->half) * n + f->half);
  f->d[o] = 0;
  q.push({0.f, o});
  while (!q.empty()) {
    auto [dv, u] = q.top();
    q.pop();
    if (dv > f->d[u]) continue;
    const long i = long(u % size_t(n)), j = long((u / size_t(n)) % size_t(n)), k = long(u / size_t(n * n));
    for (const Edge& e : edges[size_t(k)]) {
      const long i2 = i + e.di, j2 = j + e.dj;
      if (i2 < 0 || j2 < 0 || i2 >= n || j2 >= n) continue;
      const size_t v = size_t((e.k2 * n + j2) * n + i2);
      const float nd = dv + e.cost;
      if (nd < f->d[v]) {
        f->d[v] = nd;
        q.push({nd, v});
      }
    }
  }
  return f;
}

std::shared_ptr<const FreeSpaceCost> freeSpaceCost(const SequenceTable& t, double cell, double cell_theta,
                                                   double backward_factor, double& build_ms) {
  static std::mutex mu;
  static std::map<std::string, std::shared_ptr<const FreeSpaceCost>> cache;
  std::string key;
  char buf[64];
  for (double v : {t.car.wheelbase, t.car.v_max, t.car.phi_max, t.delta_t, double(t.k), double(t.rmax), cell, cell_theta,
                   backward_factor}) {
    std::snprintf(buf, sizeof buf, "%.12g/", v);
    key += buf;
  }
  std::lock_guard<std::mutex> lock(mu);
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  const auto t0 = std::chrono::steady_clock::now();
  auto f = buildFreeSpaceCost(t, cell, cell_theta, backward_factor, 3.0 * t.car.minTurnRadius());
  build_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (cache.size() > 16) cache.clear();
  cache[key] = f;
  return f;
}

} // namespace

CarPlan backchainPlan(const CarCollider& col, const SequenceTable& table, const Pose2& start, const Pose2& goal,
                      const BackchainOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  CarPlan plan;
  auto finish = [&](CarPlan& p) -> CarPlan& {
    p.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return p;
  };
  if (col.collides(start)) {
    plan.reason = "the start pose is in collision";
    return finish(plan);
  }
  if (col.collides(goal)) {
    plan.reason = "the goal pose is in collision";
    return finish(plan);
  }
  if (table.seqs.empty()) {
    plan.reason = "the sequence table is empty";
    return finish(plan);
  }
  const Box2 ws = col.workspace();
  CellGrid grid{ws, opt.cell_xy, opt.cell_theta, long(std::ceil((ws.xmax - ws.xmin) / opt.cell_xy)),
                long(std::ceil((ws.ymax - ws.ymin) / opt.cell_xy)), std::max(1L, std::lround(kTwoPi / opt.cell_theta))};
  const int rmax = std::max(0, opt.rmax);
  const double rev_cost = opt.reversal_cost < 0 ? col.car().length : opt.reversal_cost;
  // with exact_reversals every reversal count is a search state of its own (complete for R_max);
  // otherwise a state is (cell, direction) and keeps the cheapest way in, its reversals counted along
  const int rev_slots = opt.exact_reversals ? rmax + 1 : 1;
  auto key = [&](long i, long j, long k, int dir, int rev) -> uint64_t {
    return ((uint64_t((k * grid.ny + j) * grid.nx + i) * 3 + uint64_t(dir)) * uint64_t(rev_slots)) +
           uint64_t(opt.exact_reversals ? rev : 0);
  };
  long si = 0, sj = 0, sk = 0;
  grid.cellOf(start, si, sj, sk);
  auto atStart = [&](const Pose2& p) {
    long i = 0, j = 0, k = 0;
    if (grid.cellOf(p, i, j, k) && i == si && j == sj && k == sk) return true;
    return std::hypot(p.x - start.x, p.y - start.y) <= 0.5 * opt.cell_xy &&
           std::abs(wrapPi(p.theta - start.theta)) <= 0.5 * opt.cell_theta;
  };
  const HolonomicField field = holonomicField(col, start, opt.cell_xy);
  const double rmin = col.car().minTurnRadius();
  std::shared_ptr<const FreeSpaceCost> free_cost;
  if (opt.free_space_heuristic)
    free_cost = freeSpaceCost(table, opt.cell_xy, opt.cell_theta, opt.backward_factor, plan.heuristic_ms);
  auto h = [&](const Pose2& p) {
    // estimates of the length still to drive from the start to p: straight line, turning at the smallest
    // radius, the obstacle-aware distance of the reference point, and the table's own free-space cost
    double d = std::max(std::hypot(p.x - start.x, p.y - start.y), rmin * std::abs(wrapPi(p.theta - start.theta)));
    d = std::max(d, field.at(p));
    if (free_cost) d = std::max(d, free_cost->at(relative(start, p)));
    return opt.heuristic_weight * d;
  };

  std::vector<Node> nodes;
  // one slot per search state (cell × first direction × reversals): -1 = not reached
  std::vector<int> index(size_t(grid.nx * grid.ny * grid.nt) * 3 * size_t(rev_slots), -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  {
    long i = 0, j = 0, k = 0;
    grid.cellOf(goal, i, j, k);
    nodes.push_back(Node{goal, 0, -1, -1, 2, 0, false, key(i, j, k, 2, 0)});
    index[key(i, j, k, 2, 0)] = 0;
    open.push({h(goal), 0});
  }
  // Inverse motions of the table, computed once.
  std::vector<Pose2> inv(table.seqs.size());
  for (size_t s = 0; s < table.seqs.size(); ++s) inv[s] = inverse(table.seqs[s].delta);
  const double dt = table.delta_t;

  int found = -1;
  while (!open.empty()) {
    if (opt.cancel && opt.cancel->load()) {
      plan.reason = "cancelled";
      return finish(plan);
    }
    auto [f, ni] = open.top();
    open.pop();
    if (nodes[ni].closed) continue;
    nodes[ni].closed = true;
    if (nodes[ni].seq >= 0) {
      // the motion from this pose through its sequence must be free (a collision stops the car);
      // when it is not, the cell is open again for another way in
      const ActionSequence& seq = table.seqs[size_t(nodes[ni].seq)];
      bool free = true;
      Pose2 q = nodes[ni].pose;
      for (size_t a = 0; free && a < seq.actions.size(); ++a) {
        const CarAction& act = table.actions[seq.actions[a]];
        free = col.motionFree(q, act, dt);
        q = integrateArc(q, act, col.car().wheelbase, dt);
      }
      if (!free) {
        ++plan.rejected;
        index[nodes[ni].key] = -1;
        continue;
      }
    }
    ++plan.expanded;
    if (atStart(nodes[ni].pose)) {
      found = ni;
      break;
    }
    if (plan.expanded > opt.max_expansions) {
      plan.reason = "gave up after " + std::to_string(opt.max_expansions) + " expansions";
      return finish(plan);
    }
    const Node cur = nodes[ni];
    for (size_t s = 0; s < table.seqs.size(); ++s) {
      const ActionSequence& seq = table.seqs[s];
      // reversals: inside the sequence, plus one where it joins the suffix in the other direction
      const int last = seq.last_dir > 0 ? 0 : 1;
      const int rev = cur.rev + seq.reversals + (cur.dir != 2 && cur.dir != last ? 1 : 0);
      if (rev > rmax) continue;
      const Pose2 p = compose(cur.pose, inv[s]);
      long i = 0, j = 0, k = 0;
      if (!grid.cellOf(p, i, j, k)) continue;
      const int dir = seq.first_dir > 0 ? 0 : 1;
      const uint64_t kk = key(i, j, k, dir, rev);
      double step = 0;
      for (uint8_t ai : seq.actions) {
        const CarAction& a = table.actions[ai];
        step += std::abs(a.v) * dt * (a.v < 0 ? opt.backward_factor : 1.0);
      }
      const double g = cur.g + step + rev_cost * (rev - cur.rev);
      const int at = index[kk];
      if (at >= 0 && (nodes[size_t(at)].closed || nodes[size_t(at)].g <= g)) continue;
      // dominated: the same cell and direction already settled with no more reversals
      bool dominated = false;
      for (int r2 = 0; opt.exact_reversals && r2 < rev && !dominated; ++r2) {
        const int jt = index[key(i, j, k, dir, r2)];
        dominated = jt >= 0 && nodes[size_t(jt)].closed;
      }
      if (dominated) continue;
      ++plan.generated;
      // lazy collision checking: only the predecessor pose now; the motion when the node is expanded
      if (col.collides(p)) continue;
      Node n{p, g, ni, int(s), dir, rev, false, kk};
      int idx = at;
      if (idx < 0) {
        idx = int(nodes.size());
        nodes.push_back(n);
        index[kk] = idx;
      } else {
        nodes[size_t(idx)] = n;
      }
      open.push({g + h(p), idx});
    }
  }
  if (found < 0) {
    plan.reason = "the goal set is not reachable from the start cell with these sequences (R_max = " +
                  std::to_string(rmax) + ", k = " + std::to_string(table.k) + ")";
    return finish(plan);
  }
  plan.found = true;
  for (int n = found; n >= 0; n = nodes[n].parent) {
    plan.knots.push_back(nodes[n].pose);
    if (nodes[n].seq >= 0) plan.seqs.push_back(nodes[n].seq);
  }
  plan.knots.back() = goal;
  for (int s : plan.seqs) plan.length += table.seqs[s].length;
  plan.reversals = countReversals(table, planActions(table, plan));
  plan.start_gap = std::hypot(plan.knots[0].x - start.x, plan.knots[0].y - start.y);
  plan.start_gap_theta = std::abs(wrapPi(plan.knots[0].theta - start.theta));
  return finish(plan);
}

std::vector<Pose2> planPoses(const SequenceTable& table, const CarPlan& plan) {
  std::vector<Pose2> out;
  if (plan.knots.empty()) return out;
  out.push_back(plan.knots[0]);
  for (size_t i = 0; i < plan.seqs.size(); ++i) {
    std::vector<Pose2> ps = sequencePoses(table, table.seqs[plan.seqs[i]], plan.knots[i]);
    out.insert(out.end(), ps.begin(), ps.end());
  }
  return out;
}

std::vector<int> planActions(const SequenceTable& table, const CarPlan& plan) {
  std::vector<int> out;
  for (int s : plan.seqs)
    for (uint8_t a : table.seqs[s].actions) out.push_back(a);
  return out;
}

int countReversals(const SequenceTable& table, const std::vector<int>& actions) {
  int n = 0, last = 0;
  for (int a : actions) {
    const int d = table.actions[a].v > 0 ? 1 : -1;
    if (last != 0 && d != last) ++n;
    last = d;
  }
  return n;
}

} // namespace lcnp
