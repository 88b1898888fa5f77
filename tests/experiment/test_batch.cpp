// The batch runner: combinations and globs, CSV rows and the summary computed from them, the same
// rows whatever the schedule, and stopping early.
#include "core/experiment/batch.h"
#include "core/scene/scene_io.h"
#include "core/util/error.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>

using namespace lcnp;

namespace {
std::string tempDir(const std::string& name) {
  auto p = std::filesystem::temp_directory_path() / ("lcnp-batch-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p.string();
}
// Keeps the runs short: a coarser integration step; the figures stay those of real runs.
BatchSpec smallSpec() {
  BatchSpec s;
  s.tasks = "wall-sequence/wall-[12]";
  s.seeds = 2;
  s.params = {{"sim_step", 0.001}};
  return s;
}
bool sameExceptWallTime(const BatchRow& a, const BatchRow& b) {
  BatchRow x = a, y = b;
  x.wall_ms = y.wall_ms = 0;
  return csvLine(x) == csvLine(y);
}
} // namespace

TEST(BatchCombos, EveryTaskSeedAndMethodInCanonicalOrder) {
  BatchSpec s;
  s.tasks = "gap/*";
  s.seeds = 3;
  std::vector<BatchCombo> c = enumerateCombos(s);
  const size_t gap_tasks = loadScene(resolveScenePath("gap")).tasks.size();
  ASSERT_GT(gap_tasks, 0u);
  ASSERT_EQ(c.size(), gap_tasks * 3u * 2u);  // every gap task × 3 seeds × the 2 default methods
  std::set<std::string> methods;
  for (size_t i = 0; i < c.size(); ++i) {
    EXPECT_EQ(c[i].index, int(i));
    EXPECT_EQ(c[i].scene, "gap");
    methods.insert(c[i].method);
  }
  EXPECT_EQ(methods, (std::set<std::string>{"lcnp", "free_space"}));
  std::vector<std::vector<BatchCombo>> units = batchUnits(c);
  ASSERT_EQ(units.size(), gap_tasks * 2u);  // (task, method)
  for (const auto& u : units) {
    ASSERT_EQ(u.size(), 3u);
    for (size_t k = 0; k < u.size(); ++k) {
      EXPECT_EQ(u[k].seed, int(k) + 1);
      EXPECT_EQ(u[k].task, u[0].task);
      EXPECT_EQ(u[k].method, u[0].method);
    }
  }
}

TEST(BatchCombos, GlobsFilterTasksAndShapes) {
  BatchSpec s;
  s.seeds = 1;
  s.methods = {kMethodLcnp};
  s.tasks = "wall-?";  // task ids
  std::vector<BatchCombo> c = enumerateCombos(s);
  ASSERT_EQ(c.size(), 3u);
  for (const BatchCombo& x : c) EXPECT_EQ(x.scene, "wall-sequence");
  s.tasks = "*";
  s.shapes = "l-shape";
  c = enumerateCombos(s);
  ASSERT_FALSE(c.empty());
  for (const BatchCombo& x : c) EXPECT_EQ(x.shape, "l-shape");
  s.shapes = "rect-*";
  for (const BatchCombo& x : enumerateCombos(s)) EXPECT_EQ(x.shape.rfind("rect-", 0), 0u);
}

TEST(BatchCombos, BadInputIsAnInputError) {
  BatchSpec s;
  s.tasks = "no-such-task*";
  try {
    enumerateCombos(s);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(e.reason.find("no task matches"), std::string::npos) << e.reason;
    EXPECT_NE(e.reason.find("gap/l-through-gap"), std::string::npos) << "lists the tasks: " << e.reason;
  }
  s.tasks = "*";
  s.shapes = "hexagon-9";
  EXPECT_THROW(enumerateCombos(s), InputError);
  s.shapes = "*";
  s.seeds = 0;
  EXPECT_THROW(enumerateCombos(s), InputError);
  s.seeds = 1;
  s.methods = {"magic"};
  EXPECT_THROW(enumerateCombos(s), InputError);
  s.methods = {kMethodLcnp};
  s.params = {{"k", 99}};
  EXPECT_THROW(enumerateCombos(s), InputError);
}

TEST(BatchCsv, LinesRoundTripWithQuotesAndCommas) {
  BatchRow r;
  r.combo = {7, "gap", "l-through-gap", "L", "l-shape", "lcnp", "gap, narrow", 3};  // a label with a comma is quoted
  r.success = false;
  r.pushes = 123;
  r.pusher_distance = 1.25;
  r.contexts = 5;
  r.controllers_built = 4;
  r.replans = 2;
  r.stuck = 1;
  r.limit_cycles = 1;
  r.position_error = 0.0042;
  r.theta_error = 0.1;
  r.wall_ms = 55.5;
  r.failure = "gave up, \"stuck\", after 2 replans";
  BatchRow b = parseCsvLine(csvLine(r));
  EXPECT_EQ(csvLine(b), csvLine(r));
  EXPECT_EQ(b.failure, r.failure);
  EXPECT_EQ(b.combo.task, "l-through-gap");
  EXPECT_NEAR(b.theta_error, 0.1, 1e-9);
  EXPECT_THROW(parseCsvLine("1,2,3"), InputError);
}

TEST(BatchRun, SmallBatchWritesRowsAndAMatchingSummary) {
  const BatchSpec spec = smallSpec();
  std::vector<BatchCombo> combos = enumerateCombos(spec);
  ASSERT_EQ(combos.size(), 2u * 2u * 2u);
  int seen = 0;
  BatchRunOptions opt;
  opt.jobs = 2;
  opt.on_row = [&](const BatchRow&) { ++seen; };
  BatchResult result = runUnits(batchUnits(combos), spec, opt);
  EXPECT_FALSE(result.cancelled);
  const std::vector<BatchRow>& rows = result.rows;
  ASSERT_EQ(rows.size(), combos.size());
  EXPECT_EQ(seen, int(combos.size()));
  const std::string dir = tempDir("small");
  std::vector<std::string> files = writeBatchReport(dir, rows);
  for (const char* f : {"results.csv", "summary.json", "success.png", "success.svg", "pushes.png", "pushes.svg",
                        "distance.png", "distance.svg"})
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + f)) << f;
  std::vector<BatchRow> back = readResultsCsv(dir + "/results.csv");
  ASSERT_EQ(back.size(), combos.size());
  for (size_t i = 0; i < back.size(); ++i) {
    EXPECT_EQ(back[i].combo.index, combos[i].index);
    EXPECT_EQ(back[i].combo.task, combos[i].task);
    EXPECT_EQ(back[i].combo.method, combos[i].method);
    EXPECT_EQ(back[i].combo.seed, combos[i].seed);
    EXPECT_GT(back[i].pushes, 0);
    EXPECT_GE(back[i].contexts, 1);
  }
  nlohmann::json sum = nlohmann::json::parse(std::ifstream(dir + "/summary.json"));
  for (const char* m : {"lcnp", "free_space"}) {
    int runs = 0, ok = 0;
    double pushes = 0, dist = 0;
    for (const BatchRow& r : back)
      if (r.combo.method == m) ++runs, ok += r.success, pushes += r.pushes, dist += r.pusher_distance;
    const nlohmann::json& f = sum["methods"][m];
    EXPECT_EQ(f["runs"].get<int>(), runs) << m;
    EXPECT_EQ(f["successes"].get<int>(), ok) << m;
    EXPECT_NEAR(f["success_rate"]["mean"].get<double>(), double(ok) / runs, 1e-12);
    EXPECT_NEAR(f["pushes"]["mean"].get<double>(), pushes / runs, 1e-9) << m;
    EXPECT_NEAR(f["pusher_distance_m"]["mean"].get<double>(), dist / runs, 1e-6) << m;
    // Per task too.
    EXPECT_EQ(sum["tasks"]["wall-sequence/wall-1"][m]["runs"].get<int>(), 2);
  }
  // The free-space baseline uses the context-0 controller only.
  for (const BatchRow& r : back)
    if (r.combo.method == kMethodFreeSpace) EXPECT_EQ(r.contexts, 1) << csvLine(r);
}

TEST(BatchRun, SameRowsWhateverTheSchedule) {
  const BatchSpec spec = smallSpec();
  auto units = batchUnits(enumerateCombos(spec));
  BatchRunOptions one, two;
  one.jobs = 1;
  two.jobs = 2;
  std::vector<BatchRow> a = runUnits(units, spec, one).rows;
  // Reversed unit order on two threads: another schedule, the same rows.
  std::vector<std::vector<BatchCombo>> rev(units.rbegin(), units.rend());
  std::vector<BatchRow> b = runUnits(rev, spec, two).rows;
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(sameExceptWallTime(a[i], b[i])) << csvLine(a[i]) << "\n" << csvLine(b[i]);
}

TEST(BatchRun, ACancelStartsNoMoreRunsAndIsReported) {
  const BatchSpec spec = smallSpec();
  const auto units = batchUnits(enumerateCombos(spec));
  CancelToken stop = CancelToken::flag();
  BatchRunOptions opt;
  opt.jobs = 1;
  opt.cancel = stop;
  opt.on_row = [&](const BatchRow&) { stop.cancel(); };  // stop after the first row
  BatchResult r = runUnits(units, spec, opt);
  EXPECT_EQ(r.rows.size(), 1u);
  EXPECT_TRUE(r.cancelled);
}

TEST(BatchRun, ADeadlineStopsTheBatchAfterTheRunsUnderWay) {
  const BatchSpec spec = smallSpec();
  const auto units = batchUnits(enumerateCombos(spec));
  BatchRunOptions opt;
  opt.jobs = 2;
  opt.cancel = CancelToken::deadline(CancelToken::Clock::now());  // already passed: nothing starts
  auto t0 = std::chrono::steady_clock::now();
  BatchResult r = runUnits(units, spec, opt);
  EXPECT_TRUE(r.rows.empty());
  EXPECT_TRUE(r.cancelled);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(1));
  // A deadline that passes during the first runs: each thread finishes the run it is on, no more.
  opt.cancel = CancelToken::after(std::chrono::milliseconds(1));
  r = runUnits(units, spec, opt);
  EXPECT_LE(r.rows.size(), 2u);
  EXPECT_TRUE(r.cancelled);
}

TEST(BatchStats, MeanAndMedian) {
  Stat s = statOf({3, 1, 2, 10});
  EXPECT_DOUBLE_EQ(s.mean, 4.0);
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(statOf({5, 1, 3}).median, 3.0);
}

TEST(BatchMethods, TheBaselinesAreTheThesissOwn) {
  EXPECT_EQ(batchMethods(), (std::vector<std::string>{kMethodLcnp, kMethodFreeSpace, kMethodLcnpNoReplan, kMethodGeometric,
                                                      kMethodBehaviours}));
  EXPECT_EQ(methodParams(kMethodGeometric)["geometric_rule"], true);
  EXPECT_EQ(methodParams(kMethodBehaviours)["behaviours"], true);
  EXPECT_EQ(methodParams(kMethodBehaviours)["free_space_only"], false) << "the behaviours read the sensed context";
  EXPECT_EQ(methodParams(kMethodBehaviours)["max_replans"], 0) << "run like free_space";
  EXPECT_EQ(methodParams(kMethodLcnp)["behaviours"], false);
  EXPECT_EQ(methodParams(kMethodLcnp)["geometric_rule"], false);
  const nlohmann::json f = methodParams(kMethodFreeSpace);
  EXPECT_EQ(f["free_space_only"], true);   // the single free-space table, no context switching
  EXPECT_EQ(f["gray_on_failure"], false);  // no gray cells
  EXPECT_EQ(f["limit_cycle_replan"], false);
  EXPECT_EQ(f["max_replans"], 0);          // a failed segment ends the run (MaxTries)
  EXPECT_EQ(f["skip_refused"], false);
  EXPECT_EQ(methodParams(kMethodLcnpNoReplan)["max_replans"], 0);
  EXPECT_EQ(methodParams(kMethodLcnpNoReplan)["free_space_only"], false);
  try {
    methodParams("hand-coded");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(e.reason.find("lcnp_no_replan"), std::string::npos) << e.reason;
  }
  BatchSpec s;
  s.profile = "nope";
  EXPECT_THROW(enumerateCombos(s), InputError);
}

TEST(BatchRun, UnderTheThesisProfileTheFreeSpaceBaselineNeverReplans) {
  BatchSpec spec;
  spec.scenes = {"wall-sequence"};
  spec.tasks = "wall-1";
  spec.seeds = 2;
  spec.profile = "thesis";
  spec.methods = {kMethodFreeSpace, kMethodLcnp};
  BatchRunOptions o;
  o.jobs = 2;
  const std::vector<BatchRow> rows = runUnits(batchUnits(enumerateCombos(spec)), spec, o).rows;
  ASSERT_EQ(rows.size(), 4u);
  for (const BatchRow& r : rows) {
    if (r.combo.method != kMethodFreeSpace) continue;
    EXPECT_EQ(r.replans, 0) << csvLine(r);
    EXPECT_EQ(r.contexts, 1) << "context 0 only: " << csvLine(r);
    EXPECT_EQ(r.failure.find("limit cycle in segment"), std::string::npos) << csvLine(r);
  }
}

// The hand-coded behaviours (§4.2.2's first approach) get the L to the goal of a free-space
// translation task, with no table built, under the thesis's protocol and under the default one.
TEST(BatchRun, TheBehavioursReachTheGoalInFreeSpace) {
  for (const char* profile : {"thesis", "default"}) {
    BatchSpec spec;
    spec.scenes = {"open-table"};
    spec.tasks = "l-translate";
    spec.seeds = 3;
    spec.profile = profile;
    spec.methods = {kMethodBehaviours};
    BatchRunOptions o;
    o.jobs = 2;
    const std::vector<BatchRow> rows = runUnits(batchUnits(enumerateCombos(spec)), spec, o).rows;
    ASSERT_EQ(rows.size(), 3u);
    for (const BatchRow& r : rows) {
      EXPECT_TRUE(r.success) << profile << ": " << csvLine(r);
      EXPECT_EQ(r.controllers_built, 0) << "no table: " << csvLine(r);
      EXPECT_GT(r.pushes, 0);
    }
  }
}
