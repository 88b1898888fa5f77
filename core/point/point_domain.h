#pragma once
// The toy domain of chapter 1 (§1.2, Figs. 1-3, 1-13 … 1-17): a point robot on the integer lattice
// above a floor with a hole; the task is to reach the bottom of the hole.
//   Actions (PM, Fig. 1-3): the 8-neighbour moves a_0 … a_7, a_k along k·45° (a_0 = +x, a_2 = +y,
//   a_6 = −y). A move onto an obstacle point leaves the robot where it is (a guarded stop). Control
//   error: with probability `control_error` the move made is a neighbouring direction (±45°).
//   Sensing (§1.2.2): x is read with an error uniform in ±position_error (Fig. 1-17: eight times the
//   hole's width), y exactly.
//   Contexts (Fig. 1-13): which of the four axis neighbours (+x, −x, +y, −y) of the robot's point are
//   obstacles, read by a local-configuration sensor at the true point. Its error (Fig. 1-17's "random
//   context error"): the sensor returns, with equal probability, any of the contexts of the robot's
//   point and of its free 8-neighbours — the spatially local model of the thesis.
//   Controllers: ControlMap0 (Fig. 1-14) heads along the error vector; the contact controllers
//   (ControlMapB of Fig. 1-15 for the floor, and the same rule for every wall set) drop the error's
//   components that point into a wall of the context, so the robot moves along the wall instead.
//   The nominal path (Fig. 1-17): to the top centre of the hole, then straight down into it.
//   Behaviours (§1.2.3, Figs. 1-8, 1-9): MoveDown (a_6 when not Blocked below), MoveRight (a_0 when
//   Blocked below) and MoveUpAndRight (when Blocked below and to the right: a_2 for two cycles, a
//   mono-stable, then a_0), which inhibits MoveRight ("we could have the MoveUpAndRight behavior inhibit
//   the MoveRight behavior"). While its mono-stable runs it holds the one actuator, MoveDown included:
//   after the first a_2 nothing is below the robot, and MoveDown's a_6 would undo it. Blocked is read by
//   the same local-configuration sensor as the contexts (with the same random error); the behaviours
//   use no position reading and no nominal path.
#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace lcnp {

struct LatticePoint {
  int x = 0, y = 0;
};
inline bool operator==(LatticePoint a, LatticePoint b) { return a.x == b.x && a.y == b.y; }

/// Fig. 1-3's scene: the floor y ≤ 0 for x in [xmin, xmax], a hole of `hole_width` columns starting at
/// x = 0 and `hole_depth` points deep (free points y = 0 … 1 − depth); free space above the floor up to
/// ymax. Everything outside the box is an obstacle.
struct PointScene {
  int xmin = -30, xmax = 30, ymax = 20;
  int hole_width = 1;
  int hole_depth = 4;
  LatticePoint start{-14, 10};
  int start_radius = 3;  // the start is drawn uniformly from the lattice points within this radius
  /// A step on the floor: columns step_x … step_x + step_width − 1 blocked up to y = step_height
  /// (0: none, Fig. 1-3).
  int step_x = 0, step_width = 0, step_height = 0;

  bool blocked(LatticePoint p) const;
  bool inGoal(LatticePoint p) const { return p.y == 1 - hole_depth && p.x >= 0 && p.x < hole_width; }
  /// The hole's bottom centre (the final waypoint) and the top centre (the first).
  LatticePoint goal() const { return {(hole_width - 1) / 2, 1 - hole_depth}; }
  LatticePoint holeTop() const { return {(hole_width - 1) / 2, 1}; }
  /// The obstacle outline as a polygon (x, y pairs; the floor with the hole cut out), for drawing.
  std::vector<std::array<double, 2>> outline() const;
  /// The height of the obstacle's top at column x: the last blocked y below the free space.
  int topAt(int x) const;
};

/// Fig. 1-3's scene (the default PointScene).
PointScene fig13Scene();
/// Fig. 1-4b's variation as we read it (the figure's drawing is not in the text): a step on the floor
/// between the start and the hole, two points high — what MoveUpAndRight (Fig. 1-9: up two, then right)
/// is written to climb and what MoveRight alone (Fig. 1-8) runs into, whether it pushes a_0 or a_1.
PointScene fig14bScene();
/// "fig1-3" or "fig1-4b"; InputError for another name.
PointScene pointSceneNamed(const std::string& name);

/// Context bits of the point domain (Fig. 1-13), the pushing domain's order without θ.
enum PointContextBit : uint8_t { kPointPlusX = 1, kPointMinusX = 2, kPointPlusY = 4, kPointMinusY = 8 };
uint8_t pointContext(const PointScene& s, LatticePoint p);
/// The contexts the local model may return at p: p's own and its free 8-neighbours', distinct, p's first.
std::vector<uint8_t> localContexts(const PointScene& s, LatticePoint p);

/// The move of action a_k (k mod 8).
LatticePoint actionMove(int k);
/// ControlMap0 (Fig. 1-14): the action a[(k + π/8)·4/π] nearest the error's direction; -1 for a zero error.
int controlMap0(double ex, double ey);
/// The contact controller of a context (ControlMapB of Fig. 1-15 for −y): the error's components into
/// the context's walls dropped, then ControlMap0; -1 (no action) when nothing is left.
int controlMapFor(uint8_t context, double ex, double ey);

/// Lcnp and PlainMap along the nominal path; Behaviours: MoveDown, MoveRight and MoveUpAndRight
/// (Figs. 1-8, 1-9); MoveDownRight: Fig. 1-8's two alone.
enum class PointMethod { Lcnp, PlainMap, Behaviours, MoveDownRight };
const char* pointMethodName(PointMethod m);  // "lcnp", "plain_map", "behaviours", "move_down_right"
/// The action the behaviours output this cycle, given what the context sensor reads; `monostable`
/// is MoveUpAndRight's state (cycles of its output left, 0 = idle), updated. -1: no behaviour active.
int pointBehaviours(uint8_t sensed_context, bool up_and_right, int& monostable);

struct PointErrors {
  double position_error = 8;   // x sensing error, in lattice units (Fig. 1-17: 8 × the hole width)
  bool context_error = true;   // the random (spatially local) context error
  double control_error = 0.1;  // probability that a move goes ±45° off
};

struct PointRunOptions {
  PointMethod method = PointMethod::Lcnp;
  PointErrors errors;
  /// Actions before a run counts as failed: 2.5 × the 24 of the errorless path from the nominal start.
  /// The plain map gets into the hole in the end too, dithered by the sensing noise; a budget is what
  /// tells a controller that makes progress from one that wanders (the experiment plots every budget).
  int max_steps = 60;
  double eps_x = 1.0;   // a waypoint is reached when the sensed x is within this of it (and y exact)
  uint64_t seed = 1;
};

struct PointRun {
  bool success = false;        // the true point reached the hole's bottom
  int steps = 0;               // actions commanded
  int blocked_moves = 0;       // moves that ran into an obstacle (the robot stayed)
  int null_actions = 0;        // cycles where the controller output no action
  int context_errors = 0;      // cycles whose sensed context was not the true one
  int contexts_possible_gt1 = 0;  // cycles where the local model offered several contexts (ambiguous)
  int up_and_right = 0;           // times MoveUpAndRight fired (behaviours)
  LatticePoint start;
  std::vector<LatticePoint> trail;  // true points, start first
  // per action (trail[i] → trail[i + 1]): the context the controller read there (−1: the plain map
  // reads none) and the sensed x it acted on
  std::vector<int> step_contexts;
  std::vector<double> sensed_x;
  std::vector<uint8_t> contexts_seen;
  std::string failure;
};

/// One run of the method from a start drawn about scene.start (seeded).
PointRun runPoint(const PointScene& scene, const PointRunOptions& opt);

/// Runs over seeds 1..n of both methods.
struct PointSummary {
  int runs = 0, successes = 0;
  double mean_steps = 0;      // over all runs (failures count max_steps)
  double median_steps_success = 0;
  double successRate() const { return runs ? double(successes) / runs : 0.0; }
};
PointSummary summarizePointRuns(const std::vector<PointRun>& runs);
std::vector<PointRun> runPointSeeds(const PointScene& scene, PointRunOptions opt, int seeds);

nlohmann::json toJson(const PointScene& s);
nlohmann::json toJson(const PointRun& r, bool with_trail);
nlohmann::json toJson(const PointSummary& s);

} // namespace lcnp
