// Experiment 3 (§4.2.5): LCNP against the free-space controller alone (and LCNP without replanning,
// and the geometric rule) over the task library: success, pushes, and how often a segment ended
// stuck or in a limit cycle, on the tasks with obstacles together and per task label.
#include "core/experiment/batch.h"
#include "core/experiment/exp_common.h"
#include "core/scene/scene_io.h"

#include <algorithm>
#include <cstdio>
#include <set>

namespace lcnp::exp {

// The library's 600 tasks x 4 methods cost minutes per seed (every (task, method) learns its tables
// from scratch), so the experiment runs a deterministic sample of every label: the first
// kTasksPerLabel tasks of each label in each scene (the hand-placed ones come first), kSeeds seeds
// each, about as many runs as the 21-task library had at 10 seeds.
constexpr int kTasksPerLabel = 4;
constexpr int kSeeds = 5;

ExperimentResult lcnpVsFreeSpace(const ExperimentOptions& o) {
  ExperimentResult r;
  BatchSpec spec;
  spec.seeds = seedsOr(o, kSeeds, 1);
  spec.profile = o.profile;
  spec.methods = {kMethodLcnp, kMethodFreeSpace, kMethodLcnpNoReplan, kMethodGeometric, kMethodBehaviours};
  const std::vector<std::pair<std::string, std::string>> sample =
      librarySample(kTasksPerLabel, o.quick ? std::vector<std::string>{"wall-sequence", "gap"} : std::vector<std::string>{});
  const std::vector<BatchCombo> combos = sampleCombos(spec, sample);
  BatchRunOptions ro;
  ro.jobs = o.jobs;
  int done = 0;
  ro.on_row = [&](const BatchRow&) {
    if (++done % 20 == 0) say(o, std::to_string(done) + " runs done");
  };
  std::vector<BatchRow> rows = runUnits(batchUnits(combos), spec, ro).rows;
  const nlohmann::json all = summarizeRows(rows);
  // The thesis's comparison is on the tasks with obstacles: every label but free-space.
  std::vector<BatchRow> obstacle_rows;
  for (const BatchRow& b : rows)
    if (b.combo.label != "free-space") obstacle_rows.push_back(b);
  const nlohmann::json sum = summarizeRows(obstacle_rows);
  if (!o.out_dir.empty()) {
    for (const std::string& f : writeBatchReport(o.out_dir, rows)) r.files.push_back(f);
  }
  // Failure modes per method.
  Plot modes;
  modes.title = "Segment failures on the obstacle tasks (sec. 4.2.5)";
  modes.y_label = "segments per run";
  modes.categories = {"stuck", "limit cycle", "replans", "idle pushes / 10"};
  nlohmann::json methods = nlohmann::json::object();
  for (const std::string& m : spec.methods) {
    const nlohmann::json& f = sum["methods"][m];
    const double runs = std::max(1, f["runs"].get<int>());
    PlotSeries s;
    s.name = m;
    s.style = SeriesStyle::Bars;
    s.x = {0, 1, 2, 3};
    s.y = {f["stuck"].get<int>() / runs, f["limit_cycles"].get<int>() / runs, f["replans"]["mean"].get<double>(),
           f["idle_pushes"].get<int>() / runs / 10};
    modes.series.push_back(s);
    methods[m] = {{"runs", f["runs"]},
                  {"successes", f["successes"]},
                  {"success_rate", f["success_rate"]["mean"]},
                  {"mean_pushes", f["pushes"]["mean"]},
                  {"median_pushes", f["pushes"]["median"]},
                  {"mean_pusher_distance_m", f["pusher_distance_m"]["mean"]},
                  {"stuck", f["stuck"]},
                  {"limit_cycles", f["limit_cycles"]},
                  {"idle_pushes", f["idle_pushes"]},
                  {"mean_replans", f["replans"]["mean"]}};
  }
  savePlot(o, modes, "failure_modes", r.files);
  // Success per label and method.
  nlohmann::json labels = nlohmann::json::object();
  for (const auto& [l, by] : all["labels"].items())
    for (const auto& [m, f] : by.items())
      labels[l][m] = {{"runs", f["runs"]}, {"successes", f["successes"]}, {"success_rate", f["success_rate"]["mean"]},
                      {"mean_pushes", f["pushes"]["mean"]}, {"stuck", f["stuck"]}, {"limit_cycles", f["limit_cycles"]},
                      {"idle_pushes", f["idle_pushes"]}};
  r.figures = {{"methods", methods}, {"scenes", spec.scenes}, {"seeds", spec.seeds}, {"summary", all["scenes"]},
               {"labels", labels}, {"runs", rows.size()}, {"obstacle_runs", obstacle_rows.size()},
               {"tasks", sample.size()}, {"tasks_per_label_and_scene", kTasksPerLabel}};
  auto text = [&](const char* label, const nlohmann::json& f) {
    char b[200];
    std::snprintf(b, sizeof b, "%s %d/%d (%.1f pushes, %d stuck, %d limit cycles, %d idle pushes)", label,
                  f["successes"].get<int>(), f["runs"].get<int>(), f["mean_pushes"].get<double>(), f["stuck"].get<int>(),
                  f["limit_cycles"].get<int>(), f["idle_pushes"].get<int>());
    return std::string(b);
  };
  const std::string lc = text("LCNP", methods[kMethodLcnp]), fs = text("free space", methods[kMethodFreeSpace]),
                    nr = text("LCNP without replanning", methods[kMethodLcnpNoReplan]),
                    gr = text("geometric rule", methods[kMethodGeometric]),
                    hb = text("hand-coded behaviours", methods[kMethodBehaviours]);
  r.headline = lc + " vs " + fs + "; " + nr + "; " + gr + "; " + hb;
  const std::string claim = "only LCNP solves the tasks without significant limit cycling and chatter";
  r.rows.push_back({"§4.2.5", "obstacle tasks solved, LCNP", claim, lc, spec.seeds,
                    std::to_string(sample.size()) + " library tasks, the first " + std::to_string(kTasksPerLabel) +
                        " of each label in each scene (the obstacle rows leave out free-space)"});
  r.rows.push_back({"§4.2.5", "obstacle tasks solved, free-space controller alone",
                    "gets stuck and limit-cycles near obstacles", fs, spec.seeds, ""});
  r.rows.push_back({"§4.2.5", "obstacle tasks solved, LCNP without replanning", "(not reported)", nr, spec.seeds, ""});
  r.rows.push_back({"§4.2.2, Fig. 4-11", "obstacle tasks solved, the geometric rule",
                    "better than hand-coded behaviours, trouble with rotations; cannot handle every shape", gr + " vs " + hb,
                    spec.seeds, ""});
  r.rows.push_back({"§4.2.2", "obstacle tasks solved, hand-coded behaviours (follow-path, return-to-path, slide-along-contact)",
                    "no single set of behaviours handled all the shapes", hb, spec.seeds, ""});
  // Per label: LCNP against the free-space controller alone.
  for (const std::string& l : taskLabels()) {
    if (!labels.contains(l)) continue;
    const nlohmann::json& lb = labels[l];
    auto rate = [&](const char* m) {
      if (!lb.contains(m)) return std::string("-");
      char b[120];
      std::snprintf(b, sizeof b, "%d/%d (%d limit cycles)", lb[m]["successes"].get<int>(), lb[m]["runs"].get<int>(),
                    lb[m]["limit_cycles"].get<int>());
      return std::string(b);
    };
    const std::string ours = "LCNP " + rate(kMethodLcnp) + ", free space " + rate(kMethodFreeSpace);
    const char* claim = l == "free-space" ? "the free-space controller alone does well in free space (Fig. 4-14)"
                                          : "the free-space controller gets stuck or limit-cycles where LCNP succeeds";
    r.rows.push_back({"§4.2.5", "tasks solved by label: " + l, claim, ours, spec.seeds,
                      std::to_string(lb[kMethodLcnp]["runs"].get<int>() / std::max(1, spec.seeds)) + " tasks"});
  }
  return r;
}

} // namespace lcnp::exp
