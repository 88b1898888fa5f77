// lcnp puma: the Puma 560's kinematics and push motions from the command line (thesis §5.3.1).
#include "app/lcnp/cli.h"
#include "core/arm/ik.h"
#include "core/arm/push_motion.h"
#include "core/util/error.h"

#include <cmath>
#include <cstdio>
#include <iostream>

using namespace lcnp;

namespace {

double number(const std::string& what, const std::string& s) {
  try {
    size_t used = 0;
    const double v = std::stod(s, &used);
    if (used == s.size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  throw InputError("", "", what + " expects a number, got '" + s + "'");
}

nlohmann::json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
nlohmann::json mat(const Eigen::Matrix3d& R) {
  nlohmann::json j = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) j.push_back({R(r, 0), R(r, 1), R(r, 2)});
  return j;
}
nlohmann::json joints(const Joints& q) {
  nlohmann::json j = nlohmann::json::array();
  for (int i = 0; i < 6; ++i) j.push_back(q[i]);
  return j;
}
nlohmann::json jointsDeg(const Joints& q) {
  nlohmann::json j = nlohmann::json::array();
  for (int i = 0; i < 6; ++i) j.push_back(q[i] * 180.0 / kPi);
  return j;
}
nlohmann::json branchJson(const IkBranch& b) {
  return {{"name", b.name()}, {"right_arm", b.right_arm}, {"elbow_up", b.elbow_up}, {"wrist_flip", b.wrist_flip}};
}

void printPose(const Eigen::Isometry3d& T) {
  const Eigen::Vector3d p = T.translation();
  const Eigen::Matrix3d R = T.linear();
  std::printf("position  %10.6f %10.6f %10.6f  m\nrotation\n", p.x(), p.y(), p.z());
  for (int r = 0; r < 3; ++r) std::printf("          %10.6f %10.6f %10.6f\n", R(r, 0), R(r, 1), R(r, 2));
}

void printJoints(const Joints& q) {
  for (int i = 0; i < 6; ++i) std::printf(" %9.5f", q[i]);
}

Joints positionalJoints(const cli::Args& a, size_t first, const std::string& what) {
  if (a.positional.size() != first + 6)
    throw InputError("", "", what + " expects 6 joint angles in radians (Q1 ... Q6), got " +
                                 std::to_string(a.positional.size() - first));
  Joints q;
  for (int i = 0; i < 6; ++i) q[i] = number("joint " + std::to_string(i + 1), a.positional[first + i]);
  return q;
}

int runFk(const cli::Args& a, const PumaModel& m) {
  const Joints q = positionalJoints(a, 1, "puma fk");
  const Eigen::Isometry3d T = forwardKinematics(m, q);
  const IkBranch b = branchOf(m, q);
  const int out = firstJointOutsideLimits(m, q);
  if (a.json()) {
    cli::printJson({{"model", m.name}, {"joints_rad", joints(q)}, {"position", vec(T.translation())},
                    {"rotation", mat(T.linear())}, {"branch", branchJson(b)}, {"within_limits", out < 0}});
    return 0;
  }
  printPose(T);
  std::printf("branch    %s\n", b.name().c_str());
  if (out >= 0) std::printf("note: joint %d is outside its travel [%.4f, %.4f] rad\n", out + 1, m.links[out].qmin, m.links[out].qmax);
  return 0;
}

int runIk(const cli::Args& a, const PumaModel& m) {
  if (a.positional.size() != 4) throw InputError("", "", "puma ik expects X Y Z (metres), got " + std::to_string(a.positional.size() - 1) + " values");
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() << number("X", a.positional[1]), number("Y", a.positional[2]), number("Z", a.positional[3]);
  T.linear() = rpyToRotation(kPi, 0, 0);  // pointing down, as for pushing
  if (a.has("--rpy")) {
    auto r = a.nums("--rpy", 3);
    T.linear() = rpyToRotation(r[0], r[1], r[2]);
  }
  const bool all = a.has("--all");
  nlohmann::json sols = nlohmann::json::array();
  std::vector<IkSolution> list;
  for (const IkSolution& s : inverseKinematics(m, T))
    if (all || s.within_limits) list.push_back(s);
  for (const IkSolution& s : list) {
    const Eigen::Isometry3d back = forwardKinematics(m, s.q);
    sols.push_back({{"joints_rad", joints(s.q)}, {"joints_deg", jointsDeg(s.q)}, {"branch", branchJson(s.branch)},
                    {"within_limits", s.within_limits}, {"wrist_singular", s.wrist_singular},
                    {"position_error", positionError(back, T)}});
  }
  if (a.json()) {
    cli::printJson({{"model", m.name}, {"position", vec(T.translation())}, {"rotation", mat(T.linear())},
                    {"count", list.size()}, {"solutions", sols}});
    return 0;
  }
  if (list.empty()) {
    if (inverseKinematics(m, T).empty())
      std::printf("no solution: the pose is out of the arm's reach\n");
    else
      std::printf("no solution within the joint limits (lcnp puma ik ... --all lists those outside)\n");
    return 0;
  }
  std::printf("%zu solution(s), joints in radians:\n", list.size());
  for (const IkSolution& s : list) {
    std::printf("  %-18s", s.branch.name().c_str());
    printJoints(s.q);
    std::printf("%s%s\n", s.within_limits ? "" : "  (outside limits)", s.wrist_singular ? "  (wrist singular)" : "");
  }
  return 0;
}

int runPush(const cli::Args& a, const PumaModel& m) {
  if (a.positional.size() != 5) throw InputError("", "", "puma push expects X Y DX DY (table frame, metres)");
  const Vec2 start{number("X", a.positional[1]), number("Y", a.positional[2])};
  const Vec2 delta{number("DX", a.positional[3]), number("DY", a.positional[4])};
  Joints current;
  current << 0, kPi / 4, -kPi, 0, kPi / 4, 0;  // the toolbox's qn with q3 taken within its travel
  if (a.has("--from")) {
    auto v = a.nums("--from", 6);
    for (int i = 0; i < 6; ++i) current[i] = v[i];
  }
  PushPlanOptions opt;
  if (auto s = a.opt("--interp")) {
    auto k = parseInterpolation(*s);
    if (!k) throw InputError("", "", "--interp expects linear, qlq or quintic, got '" + *s + "'");
    opt.interp = *k;
  }
  opt.push_speed = a.num("--push-speed", opt.push_speed);
  RigGeometry g;
  g.pusher_length = a.num("--pusher-length", g.pusher_length);
  g.tallest_object = a.num("--lmax", g.tallest_object);
  std::vector<TableObject> objects;
  if (a.has("--box")) {
    const auto& v = a.flags.at("--box");
    for (size_t i = 0; i + 5 <= v.size(); i += 5) {
      const double x0 = number("--box", v[i]), y0 = number("--box", v[i + 1]), x1 = number("--box", v[i + 2]),
                   y1 = number("--box", v[i + 3]), h = number("--box", v[i + 4]);
      if (!(x1 > x0 && y1 > y0)) throw InputError("", "", "--box expects XMIN YMIN XMAX YMAX HEIGHT with XMAX > XMIN, YMAX > YMIN");
      objects.push_back({"box" + std::to_string(objects.size() + 1), Polygon{{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, {}}, h});
    }
  }
  const PushPlan p = planPush(m, g, current, start, delta, objects, opt);
  if (a.json()) {
    nlohmann::json wps = nlohmann::json::array(), via = nlohmann::json::array();
    for (const PushWaypoint& w : p.waypoints)
      if (!w.name.empty())  // empty when the push was refused before the waypoints were made
        wps.push_back({{"name", w.name}, {"tip", vec(w.tip)}, {"flange", vec(w.flange.translation())}});
    for (size_t i = 0; i < p.joints.size(); ++i)
      via.push_back({{"joints_rad", joints(p.joints[i])}, {"move", i == 0 ? -1 : p.move[i - 1]}});
    nlohmann::json j = {{"ok", p.ok}, {"reason", p.reason}, {"interp", interpolationName(opt.interp)}, {"l_max", p.l_max},
                        {"waypoints", wps}};
    if (p.ok)
      j.update({{"branch", branchJson(p.branch)}, {"via_points", via}, {"duration_s", p.duration()},
                {"max_deviation", p.max_deviation}, {"min_tip_height", p.min_tip_height}, {"peak_push_speed", p.peak_push_speed}});
    cli::printJson(j);
  } else if (p.ok) {
    std::printf("push (%.4f, %.4f) by (%.4f, %.4f): %s, branch %s\n", start.x, start.y, delta.x, delta.y,
                interpolationName(opt.interp), p.branch.name().c_str());
    for (const PushWaypoint& w : p.waypoints)
      std::printf("  %-12s tip %8.4f %8.4f %8.4f m\n", w.name.c_str(), w.tip.x(), w.tip.y(), w.tip.z());
    std::printf("%zu joint segments, %.2f s; tip within %.2f mm of the straight moves, lowest %.1f mm above the table, "
                "push speed <= %.3f m/s\n",
                p.trajectory.segments.size(), p.duration(), p.max_deviation * 1e3, p.min_tip_height * 1e3, p.peak_push_speed);
  }
  if (!p.ok) {
    std::cerr << "lcnp puma push: refused: " << p.reason << "\n";
    return 2;
  }
  return 0;
}

int runPuma(const cli::Args& a) {
  if (a.positional.empty()) throw InputError("", "", "puma expects fk, ik or push (see lcnp puma --help)");
  const PumaModel m = puma560();
  const std::string& what = a.positional[0];
  if (what == "fk") return runFk(a, m);
  if (what == "ik") return runIk(a, m);
  if (what == "push") return runPush(a, m);
  throw InputError("", "", "unknown puma action '" + what + "' (fk, ik or push)");
}

cli::Register reg({"puma", "Puma 560 kinematics: forward, inverse (8 branches), push motions",
                   "usage: lcnp puma fk Q1 Q2 Q3 Q4 Q5 Q6 [--json]\n"
                   "       lcnp puma ik X Y Z [--rpy R P Y] [--all] [--json]\n"
                   "       lcnp puma push X Y DX DY [--from Q1..Q6] [--interp linear|qlq|quintic] [--box XMIN YMIN XMAX YMAX H]...\n"
                   "                 [--pusher-length M] [--lmax M] [--push-speed M/S] [--json]\n\n"
                   "Model: Puma 560, standard DH, parameters of Corke's Robotics Toolbox mdl_puma560 (frame 0 on the\n"
                   "shoulder axis), joint limits of Wang & Chen 1991. Joints in radians, lengths in metres.\n"
                   "fk   prints the pose of frame 6: position and 3x3 rotation.\n"
                   "ik   prints every solution within the joint limits with its branch (right/left arm, elbow\n"
                   "     up/down, wrist flip); --all also lists those outside. The orientation defaults to\n"
                   "     pointing down (rpy = pi 0 0); --rpy is R = Rz(Y) Ry(P) Rx(R).\n"
                   "push plans a push [x y dx dy] in the table frame (thesis 5.3.1): four waypoints, IK, joint\n"
                   "     trajectories, safety checks; exit code 2 with the reason when refused. --from defaults to\n"
                   "     qn = [0 pi/4 -pi 0 pi/4 0]; --box adds an object to keep the descent point off.",
                   {{"--json", 0}, {"--rpy", 3}, {"--all", 0}, {"--from", 6}, {"--interp", 1}, {"--box", 5},
                    {"--pusher-length", 1}, {"--lmax", 1}, {"--push-speed", 1}},
                   runPuma});

} // namespace
