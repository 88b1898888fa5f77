// Local controllers tracking a path under control noise (§4.3, Fig. 4-38, §4.3.1).
#include "core/car/car_control.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lcnp {

namespace {

// splitmix64: small, seedable, the same on every platform
double uniform(uint64_t& s, double half) {
  uint64_t z = (s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  const double u = double(z >> 11) * (1.0 / 9007199254740992.0);  // [0, 1)
  return half * (2.0 * u - 1.0);
}

double metric(const CarParams& car, const Pose2& a, const Pose2& b) {
  const double r = car.minTurnRadius();
  return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) +
                   r * r * wrapPi(a.theta - b.theta) * wrapPi(a.theta - b.theta));
}

void finishResult(TrackResult& r, const SequenceTable& table, const std::vector<std::vector<Pose2>>& nominal,
                  const Pose2& goal) {
  r.reversals = 0;
  int last = 0;
  for (int a : r.actions) {
    const int d = table.actions[a].v > 0 ? 1 : -1;
    if (last && d != last) ++r.reversals;
    last = d;
  }
  double sum = 0;
  r.track_error = 0;
  for (const Pose2& p : r.poses) {
    double e = std::numeric_limits<double>::infinity();
    for (const std::vector<Pose2>& path : nominal) e = std::min(e, distanceToPath(path, {p.x, p.y}));
    r.track_error = std::max(r.track_error, e);
    sum += e;
  }
  r.mean_track_error = r.poses.empty() ? 0 : sum / double(r.poses.size());
  const Pose2& q = r.poses.back();
  r.final_position_error = std::hypot(q.x - goal.x, q.y - goal.y);
  r.final_theta_error = std::abs(wrapPi(q.theta - goal.theta));
}

// The action as executed with steering error e (the wheels stop short of a right angle).
CarAction steeredBy(const CarAction& a, double e) {
  CarAction n = a;
  n.phi = std::clamp(a.phi + e, -degToRad(89.0), degToRad(89.0));
  return n;
}

// Is action a free from q whatever the noise does to it? The motions at the two extreme steering
// errors and the longest duration bound the ones in between (the arcs of one start fan out
// monotonically with the steering angle).
bool freeUnderNoise(const CarCollider& col, const CarAction& a, double dt, const ControlNoise& noise, const Pose2& q) {
  const double t = dt * (1.0 + noise.distance);
  for (double e : {-noise.steer, 0.0, noise.steer})
    if (!col.motionFree(q, steeredBy(a, e), t)) return false;
  return true;
}

bool sequenceFree(const CarCollider& col, const SequenceTable& t, const ActionSequence& s, Pose2 q) {
  for (uint8_t ai : s.actions) {
    if (!col.motionFree(q, t.actions[ai], t.delta_t)) return false;
    q = integrateArc(q, t.actions[ai], t.car.wheelbase, t.delta_t);
  }
  return true;
}

// Knots where the path's direction of travel changes: the motion into the knot and the motion out of
// it go opposite ways along the car's heading.
std::vector<bool> cuspKnots(const std::vector<Pose2>& knots) {
  std::vector<bool> cusp(knots.size(), false);
  auto forwards = [&](size_t i) {  // the motion from knot i to knot i + 1 drives forwards
    const Pose2& a = knots[i];
    const Pose2& b = knots[i + 1];
    return (b.x - a.x) * std::cos(a.theta) + (b.y - a.y) * std::sin(a.theta) >= 0;
  };
  for (size_t i = 1; i + 1 < knots.size(); ++i) cusp[i] = forwards(i - 1) != forwards(i);
  return cusp;
}

} // namespace

double distanceToPath(const std::vector<Pose2>& path, Vec2 p) {
  if (path.empty()) return 0;
  double best = norm(p - Vec2{path[0].x, path[0].y});
  for (size_t i = 1; i < path.size(); ++i)
    best = std::min(best, pointSegmentDistance(p, {path[i - 1].x, path[i - 1].y}, {path[i].x, path[i].y}));
  return best;
}

CarMotion executeNoisy(const CarCollider& col, const CarAction& a, double dt, const ControlNoise& noise, uint64_t& rng,
                       const Pose2& q) {
  const CarAction n = steeredBy(a, uniform(rng, noise.steer));
  const double t = std::max(0.0, dt * (1.0 + uniform(rng, noise.distance)));
  CarMotion m = col.move(q, n, t);
  if (!m.collided) {
    Pose2 slipped = m.end;
    slipped.theta += uniform(rng, noise.heading);
    if (!col.collides(slipped)) m.end = slipped;
  }
  return m;
}

TrackResult trackPlan(const CarCollider& col, const SequenceTable& table, const std::vector<Pose2>& first_knots,
                      const std::vector<Pose2>& dense, const Pose2& start, const Pose2& goal, const GoalTolerance& tol,
                      const TrackOptions& opt) {
  TrackResult r;
  r.poses.push_back(start);
  uint64_t rng = opt.seed * 0x2545F4914F6CDD1Dull + 1;
  const CarCollider careful(grownCar(col.car(), opt.margin), col.obstacles(), col.workspace(), col.checkStep());
  // near the goal the table's moves are too coarse to settle into the goal set: the final approach
  // inverts a table of the same actions held a third as long
  const SequenceTable fine = buildSequenceTable(table.car, table.k + 1, table.delta_t / 3, std::max(1, table.rmax),
                                                tol.position / 2, tol.theta / 2);
  Pose2 q = start;
  std::vector<Pose2> knots = first_knots;
  size_t n = knots.size();
  size_t target = n > 1 ? 1 : 0;
  std::vector<bool> cusp = cuspKnots(knots);
  // stall detection: sequences since the car last reached a knot or came nearer the one it aims at
  int stalled = 0;
  size_t best_target = target;
  double best_distance = std::numeric_limits<double>::infinity();
  auto replan = [&]() {
    if (!opt.replan || r.replans >= opt.max_replans) return false;
    std::vector<Pose2> k, d;
    if (!opt.replan(q, k, d) || k.empty()) return false;
    ++r.replans;
    knots = std::move(k);
    r.replanned.push_back(d.empty() ? knots : d);
    n = knots.size();
    target = 0;  // see first_reach below
    cusp = cuspKnots(knots);
    stalled = 0;
    best_target = target;
    best_distance = std::numeric_limits<double>::infinity();
    return true;
  };
  while (true) {
    if (tol.contains(goal, q)) {
      r.success = true;
      break;
    }
    if (opt.cancel.cancelled()) {
      r.reason = "cancelled";
      break;
    }
    if (r.steps >= opt.max_steps) {
      r.reason = "the goal set was not reached within " + std::to_string(opt.max_steps) + " sequences";
      break;
    }
    // the knot to aim at: skip those already reached, or overtaken by a later one nearer the car;
    // a cusp is never overtaken (past it the path doubles back, so a later knot can be nearer the
    // car while the manoeuvre that the cusp starts is still ahead). A re-planned path starts at a
    // pose of the car's cell, not at the car: its first knot is reached only close by (where the car
    // stalled, the way on may be open only from there).
    const double first_reach = r.replans > 0 ? 0.25 * opt.advance_distance : opt.advance_distance;
    while (target + 1 < n && (metric(table.car, q, knots[target]) <= (target == 0 ? first_reach : opt.advance_distance) ||
                              (!cusp[target] && metric(table.car, q, knots[target + 1]) < metric(table.car, q, knots[target]))))
      ++target;
    const Pose2& aim = target + 1 < n ? knots[target] : goal;
    if (target != best_target) {
      best_target = target;
      best_distance = std::numeric_limits<double>::infinity();
      stalled = 0;
    }
    const double distance = metric(table.car, q, aim);
    if (distance < best_distance - 0.01) {
      best_distance = distance;
      stalled = 0;
    } else if (++stalled >= opt.stall_steps && replan()) {
      continue;
    }
    const Pose2 desired = relative(q, aim);
    const bool settling = target + 1 >= n && metric(table.car, q, goal) < 2.0 * norm(Vec2{table.seqs[0].delta.x, table.seqs[0].delta.y});
    const SequenceTable& tab = settling ? fine : table;
    const double null_cost = tab.forward->distance(desired, Pose2{}, InversionMetric::Euclidean);
    // min-norm inversion (eq. 3.4) among the sequences whose nominal motion from here is free; at the
    // goal a free sequence that does not improve may still be taken (the step budget bounds it)
    // the nominal motion is first checked with a body grown by a margin, so that the noise of the
    // execution has room; where nothing passes with the margin, the true body decides, its first
    // action free under any noise if one such exists (a collision would end the run)
    int chosen = -1;
    const bool last = target + 1 >= n;
    const std::vector<int> order = tab.ranked(desired);
    // the sequences share their first actions (r = 6): each is checked under noise once per step
    std::vector<int8_t> robust(tab.actions.size(), -1);
    auto robustFirst = [&](const ActionSequence& seq) {
      int8_t& v = robust[seq.actions[0]];
      if (v < 0) v = freeUnderNoise(col, tab.actions[seq.actions[0]], tab.delta_t, opt.noise, q);
      return v > 0;
    };
    for (int pass = 0; pass < 3 && chosen < 0; ++pass) {
      const CarCollider& c = pass == 0 ? careful : col;
      for (int s : order) {
        if (!last && tab.forward->distance(desired, tab.seqs[s].delta, InversionMetric::Euclidean) >= null_cost) break;
        const ActionSequence& seq = tab.seqs[s];
        if (pass < 2 && !robustFirst(seq)) continue;
        if (sequenceFree(c, tab, seq, q)) {
          chosen = s;
          break;
        }
      }
    }
    if (chosen < 0 && !last) {
      // nothing moves the car nearer this knot: plan anew from here, or else aim at the next one
      if (!replan()) ++target;
      continue;
    }
    if (chosen < 0 && replan()) continue;
    if (chosen < 0) {
      r.reason = "no sequence in the table brings the car nearer the path";
      break;
    }
    ++r.steps;
    const std::vector<uint8_t>& acts = tab.seqs[chosen].actions;
    for (size_t k = 0; k < acts.size(); ++k) {
      const uint8_t ai = acts[k];
      // the rest of the sequence was chosen from the pose before the noise: if this action could now
      // hit something, stop the sequence and invert again from where the car is (the first action
      // goes ahead when it is free nominally: it was chosen knowing the risk)
      const bool go = k == 0 ? col.motionFree(q, tab.actions[ai], tab.delta_t)
                             : freeUnderNoise(col, tab.actions[ai], tab.delta_t, opt.noise, q);
      if (!go) break;
      CarMotion m = executeNoisy(col, tab.actions[ai], tab.delta_t, opt.noise, rng, q);
      r.length += std::abs(tab.actions[ai].v) * m.time;
      q = m.end;
      r.poses.push_back(q);
      r.actions.push_back(ai);
      if (m.collided) {
        r.collided = true;
        break;
      }
      if (tol.contains(goal, q) && target + 1 >= n) break;  // in the goal set: stop the sequence here
    }
    if (r.collided) {
      r.reason = "a collision stopped the car";
      break;
    }
    if (target + 1 < n && metric(table.car, q, knots[target]) <= opt.advance_distance) ++target;
  }
  std::vector<std::vector<Pose2>> followed{dense.empty() ? first_knots : dense};  // for the tracking error
  followed.insert(followed.end(), r.replanned.begin(), r.replanned.end());
  finishResult(r, table, followed, goal);
  return r;
}

TrackResult runPlainController(const CarCollider& col, const SequenceTable& plain, const std::vector<Pose2>& waypoints,
                               const Pose2& start, const Pose2& goal, const GoalTolerance& tol, const TrackOptions& opt) {
  TrackResult r;
  r.poses.push_back(start);
  uint64_t rng = opt.seed * 0x2545F4914F6CDD1Dull + 7;
  Pose2 q = start;
  size_t target = waypoints.size() > 1 ? 1 : 0;
  while (true) {
    if (tol.contains(goal, q)) {
      r.success = true;
      break;
    }
    if (opt.cancel.cancelled()) {
      r.reason = "cancelled";
      break;
    }
    if (r.steps >= opt.max_steps) {
      r.reason = "the goal set was not reached within " + std::to_string(opt.max_steps) + " actions";
      break;
    }
    while (target + 1 < waypoints.size() && metric(plain.car, q, waypoints[target]) <= opt.advance_distance) ++target;
    const Pose2& aim = target < waypoints.size() ? waypoints[target] : goal;
    // a pure sensor-to-action map: the action whose outcome is nearest the desired motion
    const int e = plain.forward->nearest(relative(q, aim), InversionMetric::Euclidean);
    if (e < 0) {
      r.reason = "the action table is empty";
      break;
    }
    const int ai = plain.seqs[size_t(plain.forward->entries()[size_t(e)].action)].actions[0];
    ++r.steps;
    CarMotion m = executeNoisy(col, plain.actions[size_t(ai)], plain.delta_t, opt.noise, rng, q);
    r.length += std::abs(plain.actions[size_t(ai)].v) * m.time;
    q = m.end;
    r.poses.push_back(q);
    r.actions.push_back(ai);
    if (m.collided) {
      r.collided = true;
      r.reason = "a collision stopped the car";
      break;
    }
  }
  finishResult(r, plain, {waypoints}, goal);
  return r;
}

} // namespace lcnp
