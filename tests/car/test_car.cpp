// The car domain (§4.3): exact arcs, collision stop, k–δ tables, backchaining, tracking, scene files.
#include "core/car/car_run.h"
#include "core/util/error.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>

using namespace lcnp;

namespace {

// fine explicit integration of ẋ = v cos θ, ẏ = v sin θ, θ̇ = v tan φ / L (RK4)
Pose2 rk4(Pose2 q, const CarAction& a, double L, double t, int n) {
  auto f = [&](const Pose2& s) { return Pose2{a.v * std::cos(s.theta), a.v * std::sin(s.theta), a.v * std::tan(a.phi) / L}; };
  const double h = t / n;
  for (int i = 0; i < n; ++i) {
    Pose2 k1 = f(q);
    Pose2 k2 = f({q.x + 0.5 * h * k1.x, q.y + 0.5 * h * k1.y, q.theta + 0.5 * h * k1.theta});
    Pose2 k3 = f({q.x + 0.5 * h * k2.x, q.y + 0.5 * h * k2.y, q.theta + 0.5 * h * k2.theta});
    Pose2 k4 = f({q.x + h * k3.x, q.y + h * k3.y, q.theta + h * k3.theta});
    q.x += h / 6 * (k1.x + 2 * k2.x + 2 * k3.x + k4.x);
    q.y += h / 6 * (k1.y + 2 * k2.y + 2 * k3.y + k4.y);
    q.theta += h / 6 * (k1.theta + 2 * k2.theta + 2 * k3.theta + k4.theta);
  }
  return q;
}

CarScene libraryScene(const std::string& name) { return loadCarScene(carLibraryPath(name)); }

std::string writeTemp(const std::string& name, const std::string& text) {
  auto p = std::filesystem::temp_directory_path() / ("lcnp-car-test-" + name);
  std::ofstream(p) << text;
  return p.string();
}

const char* kGoodScene = R"({"format": "lcnp-car-scene/1", "name": "t", "workspace": [0, 0, 20, 10],
  "car": {"length": 4, "width": 1.8, "wheelbase": 2.5, "phi_max_deg": 35},
  "obstacles": [{"id": "box", "polygon": {"outer": [[9, 4], [11, 4], [11, 6], [9, 6]], "holes": []}}],
  "start": {"x": 2, "y": 5, "theta_deg": 0}, "goal": {"x": 16, "y": 5, "theta_deg": 0}})";

} // namespace

TEST(CarModel, ArcIntegrationMatchesFineNumericIntegration) {
  CarParams car;
  const Pose2 q0{1.0, -2.0, 0.7};
  for (const CarAction& a : carActions(car)) {
    for (double t : {0.1, 1.0, 7.5}) {
      Pose2 exact = integrateArc(q0, a, car.wheelbase, t);
      Pose2 num = rk4(q0, a, car.wheelbase, t, 4000);
      EXPECT_NEAR(exact.x, num.x, 1e-9);
      EXPECT_NEAR(exact.y, num.y, 1e-9);
      EXPECT_NEAR(exact.theta, num.theta, 1e-9);
    }
  }
  // a full circle of the smallest radius comes back to the start
  CarAction left{car.v_max, car.phi_max};
  Pose2 back = integrateArc(q0, left, car.wheelbase, kTwoPi * car.minTurnRadius() / car.v_max);
  EXPECT_NEAR(back.x, q0.x, 1e-9);
  EXPECT_NEAR(back.y, q0.y, 1e-9);
}

TEST(CarModel, ArcStepperLandsOnTheExactArcAtEveryStep) {
  CarParams car;
  const Pose2 q0{1.0, -2.0, 2.9};
  for (const CarAction& a : carActions(car)) {
    for (double dt : {1e-4, 0.05, 0.7}) {
      ArcStepper st(q0, a, car.wheelbase, dt);
      for (int i = 0; i <= 200; ++i, st.step()) {
        const Pose2 exact = integrateArc(q0, a, car.wheelbase, dt * i);
        ASSERT_NEAR(st.pose.x, exact.x, 1e-9) << "step " << i;
        ASSERT_NEAR(st.pose.y, exact.y, 1e-9) << "step " << i;
        ASSERT_NEAR(st.pose.theta, exact.theta, 1e-9) << "step " << i;
        ASSERT_NEAR(st.c, std::cos(exact.theta), 1e-12);
        ASSERT_NEAR(st.s, std::sin(exact.theta), 1e-12);
      }
    }
  }
}

TEST(CarModel, CollisionStopsTheCarAtTheObstacle) {
  CarParams car;
  Polygon wall{{{10, -5}, {11, -5}, {11, 5}, {10, 5}}, {}};
  CarCollider col(car, {wall}, Box2{-20, -20, 40, 20});
  CarMotion m = col.move({0, 0, 0}, {car.v_max, 0}, 20.0);  // would end at x = 20, through the wall
  EXPECT_TRUE(m.collided);
  const double front = m.end.x + car.length - car.rear_overhang;
  EXPECT_LE(front, 10.0 + 1e-9);               // never inside the wall
  EXPECT_GT(front, 10.0 - col.checkStep());    // stopped where it hit, not before
  EXPECT_LT(m.time, 20.0);
  // no further motion once in contact: the stopped pose collides a hair further on
  CarMotion again = col.move(m.end, {car.v_max, 0}, 5.0);
  EXPECT_LT(again.end.x - m.end.x, col.checkStep());
  // a free motion is not stopped
  CarMotion back = col.move(m.end, {-car.v_max, 0}, 2.0);
  EXPECT_FALSE(back.collided);
  EXPECT_NEAR(back.end.x, m.end.x - 2.0, 1e-12);
}

TEST(CarSequences, TableInversionReturnsASequenceThatReachesTheAskedMotion) {
  CarParams car;
  SequenceSpec spec;
  spec.rmax = 2;
  spec.kmax = 3;
  SequenceTable t = chooseSequenceTable(car, spec);
  ASSERT_GT(t.seqs.size(), 6u);
  EXPECT_LE(t.seqs.size(), t.raw_count);  // merging keeps the table below r^k growth
  for (size_t s = 0; s < t.seqs.size(); s += 3) {
    const Pose2 asked = t.seqs[s].delta;
    int got = t.invert(asked);
    ASSERT_GE(got, 0);
    // integrating the returned sequence from an arbitrary pose gives the asked motion in the car frame
    const Pose2 q{3.0, -1.0, 2.0};
    std::vector<Pose2> ps = sequencePoses(t, t.seqs[size_t(got)], q);
    Pose2 d = relative(q, ps.back());
    EXPECT_NEAR(d.x, asked.x, 1e-9);
    EXPECT_NEAR(d.y, asked.y, 1e-9);
    EXPECT_NEAR(wrapPi(d.theta - asked.theta), 0, 1e-9);
    EXPECT_LE(t.seqs[size_t(got)].reversals, spec.rmax);
  }
  // a motion between entries gets the entry nearest it
  const Pose2 between{0.3, 0.05, 0.02};
  int got = t.invert(between);
  std::vector<int> rank = t.ranked(between);
  EXPECT_EQ(got, rank.front());
}

TEST(CarSequences, MoreReversalsAllowedReachMoreNeighbouringCells) {
  CarParams car;
  SequenceSpec none, two;
  none.rmax = 0;
  two.rmax = 2;
  SequenceTable a = chooseSequenceTable(car, none), b = chooseSequenceTable(car, two);
  EXPECT_GT(b.coverage, a.coverage);
  for (const ActionSequence& s : a.seqs) EXPECT_EQ(s.reversals, 0);
}

TEST(CarSequences, ASharedTableIsBuiltOncePerCarAndSpec) {
  CarParams car;
  SequenceSpec spec;
  spec.rmax = 2;
  auto a = sharedSequenceTable(car, spec), b = sharedSequenceTable(car, spec);
  EXPECT_EQ(a.get(), b.get()) << "the same car and spec: the table kept from the first call";
  const SequenceTable fresh = chooseSequenceTable(car, spec);
  ASSERT_EQ(a->seqs.size(), fresh.seqs.size());
  EXPECT_EQ(a->k, fresh.k);
  spec.rmax = 1;
  EXPECT_NE(sharedSequenceTable(car, spec).get(), a.get()) << "another spec, another table";
  car.wheelbase = 2.7;
  spec.rmax = 2;
  EXPECT_NE(sharedSequenceTable(car, spec).get(), a.get()) << "another car, another table";
}

TEST(CarBackchain, SolvesEachSceneWithinRmaxReversals) {
  for (const std::string& name : listCarScenes()) {
    SCOPED_TRACE(name);
    CarScene sc = libraryScene(name);
    CarOptions opt;
    opt.holonomic = false;
    opt.track = false;
    CarRunResult r = runCarScene(sc, opt);
    ASSERT_TRUE(r.plan.found) << r.plan.reason;
    EXPECT_LE(r.reversals, opt.rmax);
    // the knots chain exactly: every piece of the path is a table sequence driven from the previous knot
    CarCollider col(sc.car, sc.obstaclePolygons(), sc.workspace);
    for (const Pose2& p : r.path) EXPECT_FALSE(col.collides(p));
    EXPECT_NEAR(r.plan.knots.back().x, sc.goal.x, 1e-6);
    EXPECT_LE(r.plan.start_gap, std::sqrt(2.0) * opt.cell_xy + 1e-9);  // within the start cell
  }
}

// A library scene ready to plan on: its collider and the R_max = 3 sequence table.
struct Planning {
  CarScene sc;
  CarCollider col;
  SequenceTable table;
  explicit Planning(const std::string& name)
      : sc(libraryScene(name)), col(sc.car, sc.obstaclePolygons(), sc.workspace), table(tableFor(sc.car)) {}
  static SequenceTable tableFor(const CarParams& car) {
    SequenceSpec spec;
    spec.rmax = 3;
    return chooseSequenceTable(car, spec);
  }
  // backchains from the scene's start to its goal
  CarPlan plan(const BackchainOptions& opt) const { return backchainPlan(col, table, sc.start, sc.goal, opt); }
};

TEST(CarBackchain, AnalyticShotsStartThePathAtTheStartAndSaveExpansions) {
  Planning P("open-lot");
  const CarScene& sc = P.sc;
  const CarCollider& col = P.col;
  const SequenceTable& table = P.table;
  BackchainOptions with, without;
  with.rmax = without.rmax = 3;
  without.shot_every = 0;
  CarPlan a = P.plan(with), b = P.plan(without);
  ASSERT_TRUE(a.found) << a.reason;
  ASSERT_TRUE(b.found) << b.reason;
  EXPECT_TRUE(b.lead_in.empty()) << "shot_every = 0 is pure backchaining";
  ASSERT_FALSE(a.lead_in.empty()) << "an open lot: a shot joins the start early";
  EXPECT_LT(a.expanded, b.expanded);
  EXPECT_EQ(a.start_gap, 0.0);
  EXPECT_LE(a.reversals, 3);
  // the lead-in drives the car's own actions, collision-free, from the start exactly onto knots[0]
  Pose2 q = sc.start;
  for (const CarPiece& c : a.lead_in) {
    EXPECT_NEAR(std::abs(c.action.v), sc.car.v_max, 1e-12);
    EXPECT_TRUE(c.action.phi == 0 || std::abs(std::abs(c.action.phi) - sc.car.phi_max) < 1e-12);
    EXPECT_TRUE(col.motionFree(q, c.action, c.time));
    q = integrateArc(q, c.action, sc.car.wheelbase, c.time);
  }
  EXPECT_NEAR(q.x, a.knots[0].x, 1e-6);
  EXPECT_NEAR(q.y, a.knots[0].y, 1e-6);
  const std::vector<Pose2> poses = planPoses(table, a);
  EXPECT_NEAR(poses.front().x, sc.start.x, 1e-6);
  EXPECT_NEAR(poses.back().x, sc.goal.x, 1e-6);
  // the tracking knots run along the lead-in before the backchained ones
  const std::vector<Pose2> knots = trackingKnots(table, a);
  EXPECT_GT(knots.size(), a.knots.size());
  EXPECT_NEAR(knots.back().x, sc.goal.x, 1e-6);
}

TEST(CarBackchain, ALongSearchTurnsGreedyAndStillKeepsWithinRmax) {
  // the dead end's turn is tight: the weighted search fills the corridor before it finds the way
  Planning P("dead-end-turn");
  BackchainOptions adaptive, fixed;
  adaptive.rmax = fixed.rmax = 3;
  fixed.greedy_after = 0;
  CarPlan a = P.plan(adaptive), b = P.plan(fixed);
  ASSERT_TRUE(a.found) << a.reason;
  ASSERT_TRUE(b.found) << b.reason;
  EXPECT_GT(b.expanded, adaptive.greedy_after) << "the scene does need a long search";
  EXPECT_LT(a.expanded, b.expanded);
  EXPECT_LE(a.reversals, 3);
  EXPECT_LE(a.length, 1.3 * b.length) << "greedier, not much longer";
}

TEST(CarBackchain, ShotsThatKeepFailingAreTriedLessOften) {
  // in the dead end the walls stand between the start and most expanded states
  Planning P("dead-end-turn");
  BackchainOptions backoff, fixed;
  backoff.rmax = fixed.rmax = 3;
  fixed.shot_backoff = 0;
  CarPlan a = P.plan(backoff), b = P.plan(fixed);
  ASSERT_TRUE(a.found) << a.reason;
  ASSERT_TRUE(b.found) << b.reason;
  EXPECT_GT(b.shot_tries, size_t(backoff.shot_backoff) * 4) << "the scene does waste shots";
  EXPECT_LT(a.shot_tries, b.shot_tries);
  EXPECT_GE(b.shot_tries + 1, b.expanded / size_t(fixed.shot_every)) << "fixed: every shot_every-th state";
  // never more than shot_every_max expansions between two tries
  EXPECT_GE(a.shot_tries + 1, a.expanded / size_t(backoff.shot_every_max));
  EXPECT_LE(a.reversals, 3);
}

TEST(CarBackchain, ZeroReversalsCannotTurnAroundInTheDeadEnd) {
  CarScene sc = libraryScene("dead-end-turn");
  CarOptions opt;
  opt.holonomic = false;
  opt.track = false;
  opt.rmax = 0;
  CarRunResult r = runCarScene(sc, opt);
  EXPECT_FALSE(r.plan.found);
}

TEST(CarCancel, CancelledOrPastItsDeadlineEveryStageStopsAtOnce) {
  Planning P("parallel-park");
  const CarScene& sc = P.sc;
  BackchainOptions bo;
  bo.rmax = 3;
  const CarPlan found = P.plan(bo);
  ASSERT_TRUE(found.found) << found.reason;
  CancelToken cancelled = CancelToken::flag();
  cancelled.cancel();
  for (const CancelToken& t : {cancelled, CancelToken::deadline(CancelToken::Clock::now())}) {
    bo.cancel = t;
    const CarPlan p = P.plan(bo);
    EXPECT_FALSE(p.found);
    EXPECT_EQ(p.reason, "cancelled");
    EXPECT_EQ(p.expanded, 0u);
    TrackOptions to;
    to.cancel = t;
    const TrackResult tr = trackPlan(P.col, P.table, trackingKnots(P.table, found), planPoses(P.table, found), sc.start,
                                     sc.goal, sc.tolerance, to);
    EXPECT_FALSE(tr.success);
    EXPECT_EQ(tr.reason, "cancelled");
    EXPECT_EQ(tr.steps, 0);
    const TrackResult plain = runPlainController(P.col, P.table, {sc.start, sc.goal}, sc.start, sc.goal, sc.tolerance, to);
    EXPECT_EQ(plain.reason, "cancelled");
    EXPECT_EQ(plain.steps, 0);
    CarOptions co;
    co.cancel = t;
    EXPECT_THROW(runCarScene(sc, co), Cancelled);  // in the holonomic stage
    co.holonomic = false;
    EXPECT_THROW(runCarScene(sc, co), Cancelled);  // in backchaining
  }
}

TEST(CarCancel, ALongSearchStopsPromptlyOnADeadlineOrACancelFromAnotherThread) {
  // walls around the big lot's start corner: the backchaining from the goal cannot reach it and would
  // search on to max_expansions (over 20 s on a 2-core machine)
  Planning P("big-lot");
  std::vector<Polygon> obstacles = P.sc.obstaclePolygons();
  obstacles.push_back(Polygon{{{8, 0}, {8.5, 0}, {8.5, 8.5}, {8, 8.5}}, {}});
  obstacles.push_back(Polygon{{{0, 8}, {8, 8}, {8, 8.5}, {0, 8.5}}, {}});
  const CarCollider walled(P.sc.car, obstacles, P.sc.workspace);
  ASSERT_FALSE(walled.collides(P.sc.start));
  BackchainOptions bo;
  bo.rmax = 3;
  ASSERT_TRUE(P.plan(bo).found);  // builds the free-space heuristic, kept for the plans below
  bo.cancel = CancelToken::after(std::chrono::milliseconds(200));
  auto t0 = std::chrono::steady_clock::now();
  CarPlan p = backchainPlan(walled, P.table, P.sc.start, P.sc.goal, bo);
  EXPECT_EQ(p.reason, "cancelled");
  EXPECT_LT(p.expanded, bo.max_expansions);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(3));

  const CancelToken stop = CancelToken::flag();
  std::thread canceller([stop] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    stop.cancel();
  });
  bo.cancel = stop;
  t0 = std::chrono::steady_clock::now();
  p = backchainPlan(walled, P.table, P.sc.start, P.sc.goal, bo);
  canceller.join();
  EXPECT_EQ(p.reason, "cancelled");
  EXPECT_LT(p.expanded, bo.max_expansions);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(3));
}

TEST(CarControl, PlainControllerOnTheHolonomicPathThrashes) {
  CarScene sc = libraryScene("parallel-park");
  CarOptions opt;
  opt.track = false;
  CarRunResult r = runCarScene(sc, opt);
  ASSERT_TRUE(r.holonomic.found);
  // Fig. 4-38: inverted one action at a time, the map cannot move the car sideways into the spot
  EXPECT_FALSE(r.plain.success);
  // ... it goes back and forth: far more reversals than the backchained path needs
  EXPECT_GT(r.plain.reversals, r.plain.steps / 4);
  EXPECT_GT(r.plain.reversals, 10 * std::max(1, r.reversals));
  std::printf("plain controller: %d actions, %d reversals, %s\n", r.plain.steps, r.plain.reversals, r.plain.reason.c_str());
  ASSERT_TRUE(r.plan.found);
  EXPECT_LE(r.reversals, opt.rmax);
}

TEST(CarControl, TrackingUnderNoiseReachesTheGoalOnEveryScene) {
  // the whole run of `lcnp car` (plan, then track under noise, planning again where it stalls) on
  // every library scene under five noise seeds
  int total = 0, reached = 0;
  for (const std::string& name : listCarScenes()) {
    SCOPED_TRACE(name);
    CarScene sc = libraryScene(name);
    int ok = 0;
    for (uint64_t seed = 1; seed <= 5; ++seed) {
      CarOptions opt;
      opt.holonomic = false;
      opt.seed = seed;
      CarRunResult r = runCarScene(sc, opt);
      ASSERT_TRUE(r.plan.found) << r.plan.reason;
      if (r.success) {
        ++ok;
        EXPECT_TRUE(sc.tolerance.contains(sc.goal, r.track.poses.back()));
        EXPECT_FALSE(r.track.collided);
        EXPECT_GT(r.track_error, 0.0);  // the noise did move it off the nominal path
        EXPECT_LT(r.track_error, 1.0);
        EXPECT_EQ(size_t(r.track.replans), r.track.replanned.size());
      }
    }
    std::printf("%-18s reached the goal set on %d of 5 noise seeds\n", name.c_str(), ok);
    EXPECT_GE(ok, 4);
    total += 5;
    reached += ok;
  }
  EXPECT_GE(reached, total * 95 / 100);
}

TEST(CarControl, StalledTrackingPlansAgainFromWhereTheCarIs) {
  // a nominal path straight through the open lot's island: tracking it stalls at the island
  Planning P("open-lot");
  const CarScene& sc = P.sc;
  std::vector<Pose2> knots;
  for (int i = 1; i <= 20; ++i) {
    const double u = i / 20.0;
    knots.push_back({sc.start.x + u * (sc.goal.x - sc.start.x), sc.start.y + u * (sc.goal.y - sc.start.y),
                     i < 20 ? std::atan2(sc.goal.y - sc.start.y, sc.goal.x - sc.start.x) : sc.goal.theta});
  }
  ASSERT_TRUE(P.col.collides(knots[9])) << "the straight line does cross the island";
  TrackOptions plain;
  const TrackResult stuck = trackPlan(P.col, P.table, knots, {}, sc.start, sc.goal, sc.tolerance, plain);
  EXPECT_FALSE(stuck.success) << "without re-planning the island is in the way";
  EXPECT_EQ(stuck.replans, 0);

  TrackOptions again;
  std::vector<Pose2> asked_from;
  again.replan = [&](const Pose2& from, std::vector<Pose2>& k, std::vector<Pose2>& dense) {
    asked_from.push_back(from);
    const CarPlan p = backchainPlan(P.col, P.table, from, sc.goal);
    if (!p.found) return false;
    k = trackingKnots(P.table, p);
    dense = planPoses(P.table, p);
    return true;
  };
  const TrackResult t = trackPlan(P.col, P.table, knots, {}, sc.start, sc.goal, sc.tolerance, again);
  ASSERT_TRUE(t.success) << t.reason;
  EXPECT_FALSE(t.collided);
  EXPECT_GE(t.replans, 1);
  EXPECT_LE(t.replans, again.max_replans);
  ASSERT_EQ(asked_from.size(), size_t(t.replans));
  // asked from where the car stood, which is on the executed run
  bool on_run = false;
  for (const Pose2& q : t.poses) on_run = on_run || std::hypot(q.x - asked_from[0].x, q.y - asked_from[0].y) < 1e-9;
  EXPECT_TRUE(on_run);
  EXPECT_TRUE(sc.tolerance.contains(sc.goal, t.poses.back()));
}

TEST(CarControl, WithoutNoiseTheTrackedRunFollowsThePlan) {
  CarScene sc = libraryScene("corner");
  CarOptions opt;
  opt.holonomic = false;
  opt.noise = ControlNoise{0, 0, 0};
  CarRunResult r = runCarScene(sc, opt);
  ASSERT_TRUE(r.success) << r.reason;
  // only the start gap and the lead-in (an analytic shot, followed by table inversions between knots
  // about one sequence apart) separate it from the path: within a cell
  EXPECT_LT(r.track_error, 3 * r.plan.start_gap + opt.cell_xy);
  EXPECT_EQ(r.track.reversals, r.reversals);
}

TEST(CarScene, BadSceneFilesGiveInputError) {
  EXPECT_NO_THROW(loadCarScene(writeTemp("good.json", kGoodScene)));
  auto expectError = [](const std::string& text, const std::string& pointer) {
    try {
      loadCarScene(writeTemp("bad.json", text));
      ADD_FAILURE() << "no error for " << pointer;
    } catch (const InputError& e) {
      EXPECT_EQ(e.json_path, pointer) << e.what();
    }
  };
  std::string s = kGoodScene;
  auto with = [&](const std::string& from, const std::string& to) {
    std::string t = s;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  expectError(with("\"phi_max_deg\": 35", "\"phi_max_deg\": -3"), "/car/phi_max_deg");
  expectError(with("\"wheelbase\": 2.5", "\"wheelbase\": 5"), "/car/wheelbase");
  expectError(with("\"x\": 16", "\"x\": 10"), "/goal");           // the car overlaps the box
  expectError(with("\"x\": 2,", "\"x\": 0.1,"), "/start");        // leaves the workspace
  expectError(with("\"format\": \"lcnp-car-scene/1\"", "\"format\": \"lcnp-scene/1\""), "/format");
  expectError(with("[[9, 4], [11, 4], [11, 6], [9, 6]]", "[[9, 4], [11, 6], [11, 4], [9, 6]]"), "/obstacles/0/polygon/outer");
  expectError(with("\"name\": \"t\"", "\"name\": \"t\", \"extra\": 1"), "/extra");
  EXPECT_THROW(loadCarScene(writeTemp("trunc.json", "{\"format\": ")), InputError);
  EXPECT_THROW(loadCarScene("/nonexistent/car.json"), InputError);
}

TEST(CarScene, TheFormatTellsACarSceneFromAPushingScene) {
  EXPECT_TRUE(isCarSceneJson(nlohmann::json::parse(kGoodScene)));
  EXPECT_TRUE(isCarSceneJson(carSceneToJson(libraryScene("garage"))));
  EXPECT_FALSE(isCarSceneJson({{"format", "lcnp-scene/1"}}));
  EXPECT_FALSE(isCarSceneJson({{"format", 1}}));
  EXPECT_FALSE(isCarSceneJson(nlohmann::json::array({"lcnp-car-scene/1"})));
  EXPECT_TRUE(isCarSceneRef("garage"));
  EXPECT_TRUE(isCarSceneRef(carLibraryPath("garage")));
  EXPECT_FALSE(isCarSceneRef("open-table"));  // a pushing environment
  EXPECT_FALSE(isCarSceneRef("../car/garage"));
}

TEST(CarScene, SaveAndLoadGiveTheSameScene) {
  CarScene a = libraryScene("garage");
  const std::string p = (std::filesystem::temp_directory_path() / "lcnp-car-roundtrip.json").string();
  saveCarScene(a, p);
  CarScene b = loadCarScene(p);
  EXPECT_EQ(carSceneToJson(a), carSceneToJson(b));
  ASSERT_EQ(b.obstacles.size(), a.obstacles.size());
  EXPECT_TRUE(b.obstacles[0].wall.has_value());
}
