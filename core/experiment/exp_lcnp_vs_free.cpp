// Experiment 3 (§4.2.5): LCNP against the free-space controller alone on the library's tasks with
// obstacles: success, pushes, and how often a segment ended stuck or in a limit cycle.
#include "core/experiment/batch.h"
#include "core/experiment/exp_common.h"
#include "core/scene/scene_io.h"

#include <cstdio>

namespace lcnp::exp {

ExperimentResult lcnpVsFreeSpace(const ExperimentOptions& o) {
  ExperimentResult r;
  BatchSpec spec;
  spec.seeds = seedsOr(o, 10, 1);
  spec.profile = o.profile;
  spec.methods = {kMethodLcnp, kMethodFreeSpace, kMethodLcnpNoReplan, kMethodGeometric, kMethodBehaviours};
  for (const std::string& e : listEnvironments())
    if (e != "open-table") spec.scenes.push_back(e);  // the scenes with obstacles
  if (o.quick) spec.scenes = {"wall-sequence", "gap"};
  BatchRunOptions ro;
  ro.jobs = o.jobs;
  int done = 0;
  ro.on_row = [&](const BatchRow&) {
    if (++done % 20 == 0) say(o, std::to_string(done) + " runs done");
  };
  std::vector<BatchRow> rows = runUnits(batchUnits(enumerateCombos(spec)), spec, ro).rows;
  nlohmann::json sum = summarizeRows(rows);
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
  r.figures = {{"methods", methods}, {"scenes", spec.scenes}, {"seeds", spec.seeds}, {"summary", sum["scenes"]}};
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
  r.rows.push_back({"§4.2.5", "obstacle tasks solved, LCNP", claim, lc, spec.seeds, ""});
  r.rows.push_back({"§4.2.5", "obstacle tasks solved, free-space controller alone",
                    "gets stuck and limit-cycles near obstacles", fs, spec.seeds, ""});
  r.rows.push_back({"§4.2.5", "obstacle tasks solved, LCNP without replanning", "(not reported)", nr, spec.seeds, ""});
  r.rows.push_back({"§4.2.2, Fig. 4-11", "obstacle tasks solved, the geometric rule",
                    "better than hand-coded behaviours, trouble with rotations; cannot handle every shape", gr + " vs " + hb,
                    spec.seeds, ""});
  r.rows.push_back({"§4.2.2", "obstacle tasks solved, hand-coded behaviours (follow-path, return-to-path, slide-along-contact)",
                    "no single set of behaviours handled all the shapes", hb, spec.seeds, ""});
  return r;
}

} // namespace lcnp::exp
