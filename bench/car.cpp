// bench_car [RUNS] [SCENE...]: our car planner (k–δ sequence tables + backchaining, §3.3.2, §4.3.1) against OMPL 1.5
// ReedsSheppStateSpace + RRTConnect on every scene of assets/car/ (or the scenes named), with the same collision test
// (CarCollider: the car polygon against the obstacles and the workspace, checked at the same spacing).
// OMPL runs several times per scene (median time to solution; its path is then simplified, which
// is not timed, and its length and reversals are medians too). Ends with one JSON line: ours and peer
// are the medians over scenes of the planning times (ms), ratio = peer / ours.
#include "core/car/car_run.h"

#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

using namespace lcnp;
namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct PeerRun {
  bool solved = false;
  double ms = 0, length = 0;
  int reversals = 0;
};

Pose2 poseOf(const ob::State* s) {
  const auto* se2 = s->as<ob::SE2StateSpace::StateType>();
  return {se2->getX(), se2->getY(), se2->getYaw()};
}

// cusps of a Reeds–Shepp path: sign changes of the segment lengths along every piece of the path
int reedsSheppReversals(const ob::ReedsSheppStateSpace& rs, const og::PathGeometric& path) {
  int n = 0, last = 0;
  for (size_t i = 0; i + 1 < path.getStateCount(); ++i) {
    ob::ReedsSheppStateSpace::ReedsSheppPath p = rs.reedsShepp(path.getState(i), path.getState(i + 1));
    for (double l : p.length_) {
      if (std::abs(l) < 1e-9) continue;
      const int d = l > 0 ? 1 : -1;
      if (last && d != last) ++n;
      last = d;
    }
  }
  return n;
}

// OMPL's SO(2) wants [−π, π); a heading of 180° is written as −π
double yawOf(double theta) {
  const double y = wrapPi(theta);
  return y >= kPi - 1e-12 ? -kPi : y;
}

PeerRun runOmpl(const CarScene& sc, const CarCollider& col, double time_limit) {
  auto space = std::make_shared<ob::ReedsSheppStateSpace>(sc.car.minTurnRadius());
  ob::RealVectorBounds b(2);
  b.setLow(0, sc.workspace.xmin);
  b.setHigh(0, sc.workspace.xmax);
  b.setLow(1, sc.workspace.ymin);
  b.setHigh(1, sc.workspace.ymax);
  space->setBounds(b);
  og::SimpleSetup ss(space);
  ss.setStateValidityChecker([&col](const ob::State* s) { return !col.collides(poseOf(s)); });
  // the same spacing of checks as ours: check_step metres of motion
  ss.getSpaceInformation()->setStateValidityCheckingResolution(col.checkStep() / space->getMaximumExtent());
  ob::ScopedState<ob::SE2StateSpace> start(space), goal(space);
  start->setXY(sc.start.x, sc.start.y);
  start->setYaw(yawOf(sc.start.theta));
  goal->setXY(sc.goal.x, sc.goal.y);
  goal->setYaw(yawOf(sc.goal.theta));
  ss.setStartAndGoalStates(start, goal, sc.tolerance.position);
  ss.setPlanner(std::make_shared<og::RRTConnect>(ss.getSpaceInformation()));
  ss.setup();
  PeerRun r;
  const auto t0 = std::chrono::steady_clock::now();
  ob::PlannerStatus st = ss.solve(time_limit);
  r.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  r.solved = st == ob::PlannerStatus::EXACT_SOLUTION;
  if (!r.solved) return r;
  ss.simplifySolution(1.0);
  og::PathGeometric& path = ss.getSolutionPath();
  r.length = path.length();
  r.reversals = reedsSheppReversals(*space, path);
  return r;
}

} // namespace

int main(int argc, char** argv) {
  int runs = argc > 1 ? std::max(1, std::atoi(argv[1])) : 10;
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  ompl::RNG::setSeed(7);
  std::vector<double> ours_ms, peer_ms, cold_ms;
  int solved_ours = 0, solved_peer = 0, length_ok = 0, reversals_ok = 0, faster = 0, scenes = 0;
  std::printf("%-15s | %-7s %9s %8s %4s | %-6s %9s %8s %4s | %6s\n", "scene", "ours", "plan_ms", "length", "rev",
              "ompl", "ms(med)", "length", "rev", "ratio");
  // further arguments: scene names or files to run instead of the library's
  std::vector<std::string> names;
  for (int i = 2; i < argc; ++i) names.push_back(argv[i]);
  if (names.empty()) names = listCarScenes();
  for (const std::string& name : names) {
    CarScene sc;
    try {
      sc = loadCarScene(resolveCarScenePath(name));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "bench_car: %s\n", e.what());
      return 2;
    }
    ++scenes;
    CarOptions opt;
    opt.track = false;
    opt.holonomic = false;
    std::vector<double> t;
    CarRunResult ours;
    for (int i = 0; i < 5; ++i) {
      ours = runCarScene(sc, opt);
      t.push_back(ours.plan_ms);
    }
    const double our_ms = median(t);
    cold_ms.push_back(t.front());  // the first plan also builds the table's free-space cost
    CarCollider col(sc.car, sc.obstaclePolygons(), sc.workspace);
    std::vector<double> pms, plen, prev;
    int ok = 0;
    for (int i = 0; i < runs; ++i) {
      PeerRun p = runOmpl(sc, col, 10.0);
      pms.push_back(p.ms);
      if (p.solved) {
        ++ok;
        plen.push_back(p.length);
        prev.push_back(p.reversals);
      }
    }
    const double peer = median(pms), peer_len = median(plen), peer_rev = median(prev);
    const bool found = ours.plan.found;
    solved_ours += found;
    solved_peer += ok > 0;
    if (found && ok > 0) {
      length_ok += ours.path_length <= 1.3 * peer_len;
      reversals_ok += ours.reversals <= peer_rev;
      faster += our_ms < peer;
      ours_ms.push_back(our_ms);
      peer_ms.push_back(peer);
    }
    std::printf("%-15s | %-7s %9.2f %8.2f %4d | %2d/%-3d %9.2f %8.2f %4.1f | %6.2f\n", sc.name.c_str(),
                found ? "solved" : "FAILED", our_ms, ours.path_length, ours.reversals, ok, runs, peer, peer_len, peer_rev,
                peer / our_ms);
  }
  const double o = median(ours_ms), p = median(peer_ms);
  std::printf("scenes %d: ours solved %d, OMPL solved %d; length <= 1.3x OMPL on %d, reversals <= OMPL on %d, "
              "faster on %d (of the %zu both solved)\n",
              scenes, solved_ours, solved_peer, length_ok, reversals_ok, faster, ours_ms.size());
  std::printf("median planning time over scenes: ours %.2f ms (first plan of a scene: %.2f ms), OMPL RRTConnect %.2f ms\n",
              o, median(cold_ms), p);
  nlohmann::json j = {{"bench", "car"}, {"unit", "ms"}, {"ours", o}, {"peer", p}, {"ratio", p / o}};
  std::printf("%s\n", j.dump().c_str());
  return 0;
}
