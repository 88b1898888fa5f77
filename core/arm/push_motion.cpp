#include "core/arm/push_motion.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

namespace lcnp {

namespace {

std::string fmt(const char* f, double a, double b = 0, double c = 0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

double pointSegment3(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double L2 = ab.squaredNorm();
  const double t = L2 > 0 ? std::clamp((p - a).dot(ab) / L2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

Eigen::Isometry3d interpolatePose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double s) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(a.linear()).slerp(s, Eigen::Quaterniond(b.linear())).toRotationMatrix();
  T.translation() = (1 - s) * a.translation() + s * b.translation();
  return T;
}

double distanceToBoundary(const Polygon& poly, Vec2 p) {
  double d = INFINITY;
  auto loop = [&](const Loop& l) {
    for (size_t i = 0; i < l.size(); ++i) d = std::min(d, pointSegmentDistance(p, l[i], l[(i + 1) % l.size()]));
  };
  loop(poly.outer);
  for (const Loop& h : poly.holes) loop(h);
  return d;
}

const char* kMoveNames[4] = {"transit to above the start", "descent", "push across", "lift"};

} // namespace

std::optional<std::string> rigGeometryProblem(const RigGeometry& g) {
  if (!g.table_origin.allFinite() || !std::isfinite(g.table_yaw)) return "table placement must be finite";
  if (!(g.pusher_length > 0 && std::isfinite(g.pusher_length))) return "pusher length must be positive";
  if (!(g.clearance > 0 && std::isfinite(g.clearance))) return "pusher clearance above the table must be positive";
  if (!(g.tallest_object >= 0 && std::isfinite(g.tallest_object))) return "tallest object height must be >= 0";
  if (!(g.pusher_radius >= 0 && std::isfinite(g.pusher_radius))) return "pusher radius must be >= 0";
  if (!(g.workspace.xmax > g.workspace.xmin && g.workspace.ymax > g.workspace.ymin)) return "table workspace is empty";
  if (!g.tool_rotation.allFinite() || !g.tool_rotation.isUnitary(1e-9) || g.tool_rotation.determinant() < 0)
    return "tool orientation is not a rotation";
  return std::nullopt;
}

Eigen::Vector3d tableToBase(const RigGeometry& g, Vec2 p, double h) {
  const double c = std::cos(g.table_yaw), s = std::sin(g.table_yaw);
  return g.table_origin + Eigen::Vector3d(c * p.x - s * p.y, s * p.x + c * p.y, h);
}

Vec2 baseToTable(const RigGeometry& g, const Eigen::Vector3d& p) {
  const Eigen::Vector3d d = p - g.table_origin;
  const double c = std::cos(g.table_yaw), s = std::sin(g.table_yaw);
  return {c * d.x() + s * d.y(), -s * d.x() + c * d.y()};
}

Eigen::Vector3d pusherTipInTable(const PumaModel& m, const RigGeometry& g, const Joints& q) {
  PumaModel flange = m;
  flange.tool = Eigen::Isometry3d::Identity();
  const Eigen::Isometry3d F = forwardKinematics(flange, q);
  const Eigen::Vector3d tip = F.translation() + g.pusher_length * F.linear().col(2);
  const Vec2 xy = baseToTable(g, tip);
  return {xy.x, xy.y, tip.z() - g.table_origin.z()};
}

std::array<PushWaypoint, 4> pushWaypoints(const RigGeometry& g, Vec2 start, Vec2 delta, double l_max) {
  const Vec2 end = start + delta;
  const double low = g.clearance, high = g.clearance + l_max;  // tip heights above the table
  const Vec2 xy[4] = {start, start, end, end};
  const double h[4] = {high, low, low, high};
  const char* names[4] = {"above start", "down", "across", "up"};
  std::array<PushWaypoint, 4> w;
  for (int i = 0; i < 4; ++i) {
    w[i].name = names[i];
    w[i].tip = tableToBase(g, xy[i], h[i]);
    w[i].flange = Eigen::Isometry3d::Identity();
    w[i].flange.linear() = g.tool_rotation;
    // The tip is pusher_length along z6 from the flange (so the flange sits at z_p + L (+ l_max)).
    w[i].flange.translation() = w[i].tip - g.pusher_length * g.tool_rotation.col(2);
  }
  return w;
}

PushPlan planPush(const PumaModel& model, const RigGeometry& g, const Joints& current, Vec2 start, Vec2 delta,
                  const std::vector<TableObject>& objects, const PushPlanOptions& opt) {
  PushPlan p;
  auto refuse = [&](std::string why) {
    p.ok = false;
    p.reason = std::move(why);
    return p;
  };
  PumaModel m = model;
  m.tool = Eigen::Isometry3d::Identity();

  // ---- inputs ----
  if (auto e = rigGeometryProblem(g)) return refuse("rig geometry: " + *e);
  if (auto e = ratesProblem(opt.rates)) return refuse("joint rates: " + *e);
  if (auto e = ratesProblem(opt.rate_limits)) return refuse("joint rate limits: " + *e);
  for (int j = 0; j < 6; ++j) {
    if (opt.rates.vmax[j] > opt.rate_limits.vmax[j])
      return refuse(fmt("joint %.0f velocity %.3g rad/s exceeds the limit %.3g rad/s", j + 1, opt.rates.vmax[j], opt.rate_limits.vmax[j]));
    if (opt.rates.amax[j] > opt.rate_limits.amax[j])
      return refuse(fmt("joint %.0f acceleration %.3g rad/s^2 exceeds the limit %.3g rad/s^2", j + 1, opt.rates.amax[j], opt.rate_limits.amax[j]));
  }
  if (!(opt.push_speed > 0 && std::isfinite(opt.push_speed))) return refuse("push speed must be positive");
  if (!(opt.max_deviation > 0 && std::isfinite(opt.max_deviation))) return refuse("max deviation must be positive");
  if (!current.allFinite()) return refuse("current joints are not finite");
  if (int j = firstJointOutsideLimits(m, current, 1e-9); j >= 0)
    return refuse(fmt("current joint %.0f (%.4f rad) is outside its travel", j + 1, current[j]));
  if (!std::isfinite(start.x) || !std::isfinite(start.y) || !std::isfinite(delta.x) || !std::isfinite(delta.y))
    return refuse("push must be finite numbers");
  if (norm(delta) < 1e-6) return refuse("push of zero length");
  const Vec2 end = start + delta;
  if (!g.workspace.contains(start)) return refuse(fmt("push start (%.4f, %.4f) lies outside the table workspace", start.x, start.y));
  if (!g.workspace.contains(end)) return refuse(fmt("push end (%.4f, %.4f) lies outside the table workspace", end.x, end.y));

  // ---- the descent point must be clear of every object ----
  p.l_max = g.tallest_object;
  for (const TableObject& o : objects) {
    if (!(o.height >= 0 && std::isfinite(o.height))) return refuse("object '" + o.id + "' has no valid height");
    p.l_max = std::max(p.l_max, o.height);
    if (pointInPolygon(o.polygon, start))
      return refuse(fmt("descent point (%.4f, %.4f) lies over object '", start.x, start.y) + o.id + "'");
    if (distanceToBoundary(o.polygon, start) < g.pusher_radius)
      return refuse(fmt("descent point (%.4f, %.4f) lies within the pusher radius %.4f m of object '", start.x, start.y,
                        g.pusher_radius) + o.id + "'");
  }
  p.waypoints = pushWaypoints(g, start, delta, p.l_max);

  // ---- IK along the moves ----
  auto solve = [&](const Eigen::Isometry3d& T, const Joints& from, const std::string& what) -> std::optional<IkSolution> {
    if (auto s = nearestInverseKinematics(m, T, from)) return s;
    const auto all = inverseKinematics(m, T, from);
    const Eigen::Vector3d x = T.translation();
    if (all.empty()) {
      p.reason = what + fmt(" (flange at %.4f, %.4f, %.4f m) is out of the arm's reach", x.x(), x.y(), x.z());
    } else {
      std::string which;
      for (const IkSolution& s : all) {
        const int j = firstJointOutsideLimits(m, s.q, 1e-12);
        which += (which.empty() ? "" : ", ") + s.branch.name() + " joint " + std::to_string(j + 1);
      }
      p.reason = what + fmt(" (flange at %.4f, %.4f, %.4f m) is reachable only outside the joint limits", x.x(), x.y(), x.z()) +
                 " (" + which + ")";
    }
    return std::nullopt;
  };

  const Eigen::Isometry3d here = forwardKinematics(m, current);
  auto first = solve(p.waypoints[0].flange, current, "waypoint 1 (above start)");
  if (!first) return refuse(p.reason);
  p.branch = first->branch;
  p.joints = {current};

  auto tipOf = [&](const Joints& q) -> Eigen::Vector3d {
    const Eigen::Isometry3d F = forwardKinematics(m, q);
    return F.translation() + g.pusher_length * F.linear().col(2);
  };
  // Largest distance of the tip from the straight line while joints move straight from qa to qb.
  auto deviation = [&](const Joints& qa, const Joints& qb) {
    const Eigen::Vector3d A = tipOf(qa), B = tipOf(qb);
    double d = 0;
    for (int k = 1; k < 32; ++k) d = std::max(d, pointSegment3(tipOf(qa + (k / 32.0) * (qb - qa)), A, B));
    return d;
  };

  // Adds the via points of one straight Cartesian move, halving it until the joint-space path
  // stays within max_deviation of the line; every via point must stay on the push's branch.
  std::function<bool(int, const Eigen::Isometry3d&, const Joints&, const Eigen::Isometry3d&, const Joints&, int, const IkBranch&)> refine =
      [&](int move, const Eigen::Isometry3d& A, const Joints& qa, const Eigen::Isometry3d& B, const Joints& qb, int depth,
          const IkBranch& hold) {
        const double dev = deviation(qa, qb);
        if (dev <= opt.max_deviation) {
          p.joints.push_back(qb);
          p.move.push_back(move);
          p.max_deviation = std::max(p.max_deviation, dev);
          return true;
        }
        if (depth >= opt.max_split_depth) {
          p.reason = std::string(kMoveNames[move]) +
                     fmt(": the joint-space path strays %.3g mm from the straight move (limit %.3g mm)", dev * 1e3, opt.max_deviation * 1e3);
          return false;
        }
        const Eigen::Isometry3d M = interpolatePose(A, B, 0.5);
        auto mid = solve(M, qa, std::string(kMoveNames[move]) + " via point");
        if (!mid) return false;
        if (!(mid->branch == hold)) {
          p.reason = std::string(kMoveNames[move]) + " would change the arm's branch from " + hold.name() + " to " +
                     mid->branch.name() + " (it passes a singularity)";
          return false;
        }
        return refine(move, A, qa, M, mid->q, depth + 1, hold) && refine(move, M, mid->q, B, qb, depth + 1, hold);
      };

  // Transit. A tip below the approach height first rises straight up (nothing stands above it
  // unless it starts inside an object, which is refused); then a straight Cartesian move when the
  // arm is already on the push's branch, else one joint move (checked for clearance below).
  Eigen::Isometry3d from = here;
  Joints qfrom = current;
  const IkBranch currentBranch = branchOf(m, current);
  const bool wristClear = std::abs(std::sin(current[4] + m.links[4].offset)) > 1e-3;
  {
    const Eigen::Vector3d tip0 = here.translation() + g.pusher_length * here.linear().col(2);
    const double h0 = tip0.z() - g.table_origin.z(), safe = g.clearance + p.l_max;
    const Vec2 xy0 = baseToTable(g, tip0);
    for (const TableObject& o : objects)
      if (h0 < o.height && pointInPolygon(o.polygon, xy0))
        return refuse("the pusher tip starts inside object '" + o.id + "'; move the arm clear first");
    if (h0 < safe - 1e-9) {
      Eigen::Isometry3d up = here;
      up.translation().z() += safe - h0;
      auto lifted = solve(up, current, "lift from the current pose");
      if (!lifted) return refuse(p.reason);
      if (!(lifted->branch == currentBranch) || !wristClear) {
        p.joints.push_back(lifted->q);
        p.move.push_back(0);
      } else if (!refine(0, here, current, up, lifted->q, 0, currentBranch)) {
        return refuse(p.reason);
      }
      from = up;
      qfrom = lifted->q;
    }
  }
  if (branchOf(m, qfrom) == p.branch && std::abs(std::sin(qfrom[4] + m.links[4].offset)) > 1e-3) {
    if (!refine(0, from, qfrom, p.waypoints[0].flange, first->q, 0, p.branch)) return refuse(p.reason);
  } else {
    p.joints.push_back(first->q);
    p.move.push_back(0);
  }
  Joints q = first->q;
  for (int w = 1; w < 4; ++w) {
    auto s = solve(p.waypoints[w].flange, q, "waypoint " + std::to_string(w + 1) + " (" + p.waypoints[w].name + ")");
    if (!s) return refuse(p.reason);
    if (!(s->branch == p.branch))
      return refuse(std::string(kMoveNames[w]) + " would change the arm's branch from " + p.branch.name() + " to " + s->branch.name());
    if (!refine(w, p.waypoints[w - 1].flange, q, p.waypoints[w].flange, s->q, 0, p.branch)) return refuse(p.reason);
    q = s->q;
  }

  // ---- clearance of the pusher rod (flange to tip): never below the table; on the way in (transit,
  // descent) never inside an object below its height. Samples ≤ 0.01 rad apart on every joint. ----
  p.min_tip_height = INFINITY;
  for (size_t i = 0; i + 1 < p.joints.size(); ++i) {
    const Joints &qa = p.joints[i], &qb = p.joints[i + 1];
    const int n = std::max(32, int(std::ceil((qb - qa).cwiseAbs().maxCoeff() / 0.01)));
    for (int k = 0; k <= n; ++k) {
      const Eigen::Isometry3d F = forwardKinematics(m, qa + (double(k) / n) * (qb - qa));
      for (int r = 4; r >= 0; --r) {  // tip first
        const Eigen::Vector3d pt = F.translation() + (r / 4.0) * g.pusher_length * F.linear().col(2);
        const double h = pt.z() - g.table_origin.z();
        if (r == 4) p.min_tip_height = std::min(p.min_tip_height, h);
        const char* part = r == 4 ? "pusher tip" : r == 0 ? "flange" : "pusher rod";
        if (h <= 0)
          return refuse(std::string(kMoveNames[p.move[i]]) + ": the " + part + fmt(" would reach %.1f mm below the table surface", -h * 1e3));
        if (p.move[i] > 1) continue;  // the push itself and the lift run through where the object was
        const Vec2 xy = baseToTable(g, pt);
        for (const TableObject& o : objects)
          if (h < o.height && pointInPolygon(o.polygon, xy))
            return refuse(std::string(kMoveNames[p.move[i]]) + ": the " + part + " would pass over object '" + o.id +
                          fmt("' %.1f mm above the table, below its height %.1f mm", h * 1e3, o.height * 1e3));
      }
    }
  }

  // ---- time: joint rates, then slow the push down to the quasi-static tip speed ----
  p.trajectory.segments.clear();
  for (size_t i = 0; i + 1 < p.joints.size(); ++i) {
    JointSegment seg = planSegment(p.joints[i], p.joints[i + 1], opt.interp, opt.rates);
    if (p.move[i] == 2) {
      // Peak tip speed of a segment, sampled; then the shortest duration that keeps it under
      // push_speed (found by bracketing and bisection, since the profile's shape changes when stretched).
      auto peakSpeed = [&](const JointSegment& sg) {
        double peak = 0;
        const double T = sg.duration();
        const int n = 256;
        Eigen::Vector3d prev = tipOf(sg.sample(0).q);
        for (int k = 1; k <= n; ++k) {
          const Eigen::Vector3d cur = tipOf(sg.sample(T * k / n).q);
          peak = std::max(peak, (cur - prev).norm() / (T / n));
          prev = cur;
        }
        return peak;
      };
      double peak = peakSpeed(seg);
      if (peak > opt.push_speed) {
        double lo = seg.duration(), hi = lo * peak / opt.push_speed;
        JointSegment best = planSegment(p.joints[i], p.joints[i + 1], opt.interp, opt.rates, hi);
        for (int grow = 0; (peak = peakSpeed(best)) > opt.push_speed; ++grow) {
          if (grow == 20) return refuse(fmt("push across: cannot bring the tip speed (%.3f m/s) under %.3f m/s", peak, opt.push_speed));
          lo = hi;
          hi *= 2;
          best = planSegment(p.joints[i], p.joints[i + 1], opt.interp, opt.rates, hi);
        }
        for (int it = 0; it < 14; ++it) {
          const double mid = 0.5 * (lo + hi);
          JointSegment cand = planSegment(p.joints[i], p.joints[i + 1], opt.interp, opt.rates, mid);
          if (peakSpeed(cand) <= opt.push_speed) {
            hi = mid;
            best = cand;
          } else {
            lo = mid;
          }
        }
        seg = best;
        peak = peakSpeed(seg);
      }
      p.peak_push_speed = std::max(p.peak_push_speed, peak);
    }
    p.trajectory.segments.push_back(seg);
  }
  const RateUse use = rateUse(p.trajectory, opt.rate_limits, 2e-3);
  if (use.velocity > 1 + 1e-9 || use.acceleration > 1 + 1e-9)
    return refuse(fmt("the trajectory would use %.0f%% of a joint's velocity limit and %.0f%% of its acceleration limit",
                      use.velocity * 100, use.acceleration * 100));
  p.ok = true;
  p.reason.clear();
  return p;
}

} // namespace lcnp
