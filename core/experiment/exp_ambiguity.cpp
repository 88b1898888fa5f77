// Ambiguous contexts (§1.2.4) and knowledge-set estimation (eq. 6.7) on the library's tasks near
// obstacles. Four engine settings over the same tasks and seeds:
//   nearest/plain      today's engine: the estimate's nearest free cell gives the context
//   random/plain       the thesis: when the sensing ball meets cells of several contexts, one at random
//   nearest/knowledge  the knowledge set's centre is the estimate, its box the region of ambiguity
//   random/knowledge   both
// Reported per setting: success, pushes, the fraction of cycles that were ambiguous, how often the
// random choice differed from the nearest cell's, and the mean distance of the estimate from the truth.
#include "core/experiment/exp_common.h"
#include "core/session/session.h"

#include <atomic>
#include <cstdio>
#include <mutex>
#include <thread>

namespace lcnp::exp {

namespace {

struct Setting {
  const char* contexts;
  const char* estimator;
  std::string name() const { return std::string(contexts) + "/" + estimator; }
};

struct Tally {
  int runs = 0, successes = 0;
  long pushes = 0, cycles = 0, ambiguous = 0, changed = 0, resets = 0;
  double estimate_error = 0;  // Σ over runs of each run's mean
  void add(const RunMetrics& m) {
    ++runs;
    successes += m.success;
    pushes += m.steps;
    cycles += m.cycles;
    ambiguous += m.ambiguous_cycles;
    changed += m.random_context_changes;
    resets += m.knowledge_resets;
    estimate_error += m.meanEstimateError();
  }
  nlohmann::json json() const {
    const double n = std::max(1, runs);
    return {{"runs", runs},
            {"successes", successes},
            {"success_rate", successes / n},
            {"mean_pushes", pushes / n},
            {"ambiguous_fraction", cycles ? double(ambiguous) / cycles : 0.0},
            {"random_changes_fraction", cycles ? double(changed) / cycles : 0.0},
            {"knowledge_resets", resets},
            {"mean_estimate_error_mm", 1000 * estimate_error / n}};
  }
};

} // namespace

ExperimentResult ambiguousContexts(const ExperimentOptions& o) {
  ExperimentResult r;
  std::vector<std::pair<std::string, std::string>> tasks = {{"wall-sequence", "wall-1"}, {"gap", "square-through-gap"}};
  if (!o.quick) {
    for (const char* t : {"wall-2", "slalom"}) tasks.push_back({"wall-sequence", t});
    for (const char* t : {"l-through-gap", "tri-through-gap"}) tasks.push_back({"gap", t});
    for (const char* t : {"c-l", "c-square"}) tasks.push_back({"clutter", t});
    for (const char* t : {"slide-below", "slide-above"}) tasks.push_back({"wall-slide", t});
    tasks.push_back({"peg-in-hole", "insert"});
  }
  const std::vector<Setting> settings = {{"nearest", "plain"}, {"random", "plain"}, {"nearest", "knowledge"}, {"random", "knowledge"}};
  const int seeds = seedsOr(o, 5, 2);
  // Units of one (setting, task) with its seeds, each on its own Session, spread over threads.
  struct Unit {
    size_t setting, task;
  };
  std::vector<Unit> units;
  for (size_t s = 0; s < settings.size(); ++s)
    for (size_t t = 0; t < tasks.size(); ++t) units.push_back({s, t});
  std::vector<Tally> by_setting(settings.size());
  std::vector<std::vector<Tally>> by_task(settings.size(), std::vector<Tally>(tasks.size()));
  std::mutex mu;
  std::atomic<size_t> next{0};
  auto work = [&] {
    for (size_t u = next++; u < units.size(); u = next++) {
      const Setting& st = settings[units[u].setting];
      const auto& [scene, task] = tasks[units[u].task];
      Session s;
      s.loadScene(scene);
      s.setProfile(o.profile);
      s.selectTask(task);
      s.setParams({{"contexts", st.contexts}, {"estimator", st.estimator}});
      Tally t;
      for (int seed = 1; seed <= seeds; ++seed) {
        s.setParams({{"seed", seed}});
        s.reset();
        t.add(s.run());
      }
      std::lock_guard<std::mutex> lock(mu);
      by_task[units[u].setting][units[u].task] = t;
      say(o, st.name() + " " + scene + "/" + task + ": " + std::to_string(t.successes) + "/" + std::to_string(t.runs));
    }
  };
  const int jobs = std::max(1, std::min<int>(o.jobs > 0 ? o.jobs : int(std::thread::hardware_concurrency()), int(units.size())));
  std::vector<std::thread> pool;
  for (int j = 0; j < jobs; ++j) pool.emplace_back(work);
  for (auto& th : pool) th.join();
  nlohmann::json per_setting = nlohmann::json::object(), per_task = nlohmann::json::object();
  for (size_t s = 0; s < settings.size(); ++s) {
    Tally all;
    for (size_t t = 0; t < tasks.size(); ++t) {
      const Tally& x = by_task[s][t];
      all.runs += x.runs, all.successes += x.successes, all.pushes += x.pushes, all.cycles += x.cycles;
      all.ambiguous += x.ambiguous, all.changed += x.changed, all.resets += x.resets, all.estimate_error += x.estimate_error;
      per_task[tasks[t].first + "/" + tasks[t].second][settings[s].name()] = x.json();
    }
    by_setting[s] = all;
    per_setting[settings[s].name()] = all.json();
  }
  Plot p;
  p.title = "Ambiguous contexts and knowledge sets on the library (sec. 1.2.4, eq. 6.7)";
  p.y_label = "rate";
  p.categories = {"success", "ambiguous cycles", "random choice changed", "estimate error / 1 cm"};
  for (size_t s = 0; s < settings.size(); ++s) {
    const nlohmann::json j = by_setting[s].json();
    PlotSeries b;
    b.name = settings[s].name();
    b.style = SeriesStyle::Bars;
    b.x = {0, 1, 2, 3};
    b.y = {j["success_rate"].get<double>(), j["ambiguous_fraction"].get<double>(), j["random_changes_fraction"].get<double>(),
           j["mean_estimate_error_mm"].get<double>() / 10};
    p.series.push_back(b);
  }
  savePlot(o, p, "ambiguity", r.files);
  std::vector<std::string> task_names;
  for (const auto& [a, b] : tasks) task_names.push_back(a + "/" + b);
  r.figures = {{"settings", per_setting}, {"tasks", per_task}, {"task_list", task_names}, {"seeds", seeds}};
  const nlohmann::json &np = per_setting["nearest/plain"], &rp = per_setting["random/plain"], &nk = per_setting["nearest/knowledge"];
  char h[400];
  std::snprintf(h, sizeof h,
                "%.0f%% of cycles ambiguous; success nearest %.2f, random %.2f (choice changed in %.0f%% of cycles); "
                "estimate error plain %.1f mm, knowledge set %.1f mm (success %.2f)",
                100 * np["ambiguous_fraction"].get<double>(), np["success_rate"].get<double>(), rp["success_rate"].get<double>(),
                100 * rp["random_changes_fraction"].get<double>(), np["mean_estimate_error_mm"].get<double>(),
                nk["mean_estimate_error_mm"].get<double>(), nk["success_rate"].get<double>());
  r.headline = h;
  const int runs = np["runs"].get<int>();
  char ours[200];
  std::snprintf(ours, sizeof ours, "%.0f%% of cycles ambiguous", 100 * np["ambiguous_fraction"].get<double>());
  r.rows.push_back({"§1.2.4", "cycles whose sensing ball meets cells of several contexts", "not measured", ours, runs,
                    std::to_string(tasks.size()) + " library tasks near obstacles"});
  std::snprintf(ours, sizeof ours, "random %.2f vs nearest %.2f", rp["success_rate"].get<double>(), np["success_rate"].get<double>());
  r.rows.push_back({"§1.2.4", "success choosing an ambiguous context at random vs the nearest cell's",
                    "random choice among the possible controllers (no rate given)", ours, runs, ""});
  std::snprintf(ours, sizeof ours, "%.1f mm vs %.1f mm plain; success %.2f vs %.2f", nk["mean_estimate_error_mm"].get<double>(),
                np["mean_estimate_error_mm"].get<double>(), nk["success_rate"].get<double>(), np["success_rate"].get<double>());
  r.rows.push_back({"§6.3, eq. 6.7", "knowledge-set estimate: mean position error and success vs the plain reading",
                    "future work (not implemented in the thesis)", ours, runs, ""});
  std::snprintf(ours, sizeof ours, "%.0f%% with the knowledge set vs %.0f%% with the sensing ball",
                100 * nk["ambiguous_fraction"].get<double>(), 100 * np["ambiguous_fraction"].get<double>());
  r.rows.push_back({"§3.4, Fig. 3-14c", "ambiguous cycles when the forward projection (knowledge set) narrows the region",
                    "forward projection can tell A from B (illustrated, no number)", ours, runs,
                    std::to_string(nk["knowledge_resets"].get<int>()) + " resets: readings outside the projected set"});
  return r;
}

} // namespace lcnp::exp
