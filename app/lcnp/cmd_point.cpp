// lcnp point: the chapter-1 point robot (§1.2, Fig. 1-17) — LCNP's local controllers and the plain
// map over seeds, with the thesis's errors or others; traces drawn with --out.
#include "app/lcnp/cli.h"
#include "core/experiment/point_plot.h"
#include "core/util/error.h"

#include <cstdio>
#include <filesystem>

using namespace lcnp;
using nlohmann::json;

namespace {

int run(const cli::Args& a) {
  if (!a.positional.empty()) throw InputError("", "", "lcnp point takes no positional argument");
  const PointScene scene = pointSceneNamed(a.str("--scene", "fig1-3"));
  PointRunOptions opt;
  const long seeds = a.integer("--seeds", 100);
  if (seeds < 1 || seeds > 100000) throw InputError("", "", "--seeds expects a count from 1 to 100000");
  const long budget = a.integer("--budget", opt.max_steps);
  if (budget < 1 || budget > 100000) throw InputError("", "", "--budget expects a count from 1 to 100000");
  opt.max_steps = int(budget);
  const double err = a.num("--position-error", opt.errors.position_error);
  if (!(err >= 0 && err <= 100)) throw InputError("", "", "--position-error expects hole widths in 0..100");
  opt.errors.position_error = err * scene.hole_width;
  const double ce = a.num("--control-error", opt.errors.control_error);
  if (!(ce >= 0 && ce <= 1)) throw InputError("", "", "--control-error expects a probability in 0..1");
  opt.errors.control_error = ce;
  if (a.has("--no-context-error")) opt.errors.context_error = false;
  json out = {{"scene", toJson(scene)}, {"seeds", seeds}, {"budget", opt.max_steps},
              {"errors", {{"position_error", opt.errors.position_error}, {"context_error", opt.errors.context_error},
                          {"control_error", opt.errors.control_error}}}};
  json files = json::array();
  for (PointMethod m : {PointMethod::Lcnp, PointMethod::PlainMap, PointMethod::Behaviours, PointMethod::MoveDownRight}) {
    opt.method = m;
    std::vector<PointRun> runs = runPointSeeds(scene, opt, int(seeds));
    const PointSummary s = summarizePointRuns(runs);
    out[pointMethodName(m)] = toJson(s);
    if (!a.json())
      std::printf("%-15s %d/%d in the hole within %d actions (rate %.2f), median %.0f actions\n", pointMethodName(m),
                  s.successes, s.runs, opt.max_steps, s.successRate(), s.median_steps_success);
    if (auto dir = a.opt("--out")) {
      std::filesystem::create_directories(*dir);
      runs.resize(std::min<size_t>(runs.size(), 6));
      const std::string title = pointTraceTitle(m);
      for (const std::string& f : writePlot(pointTracePlot(scene, runs, title), *dir + "/traces_" + pointMethodName(m)))
        files.push_back(f);
    }
  }
  out["files"] = files;
  if (a.json()) cli::printJson(out);
  else if (!files.empty()) std::printf("traces in %s/\n", a.str("--out").c_str());
  return 0;
}

cli::Register reg({"point", "the chapter-1 point robot: local controllers vs the plain map (Fig. 1-17)",
                   "usage: lcnp point [--scene fig1-3|fig1-4b] [--seeds N] [--budget N] [--position-error W]\n"
                   "                  [--control-error P] [--no-context-error] [--out DIR] [--json]\n\n"
                   "A point robot on the lattice above a floor with a one-column hole (§1.2), 8-neighbour moves,\n"
                   "the x position read with an error uniform in +-W hole widths (default 8, Fig. 1-17), y exact,\n"
                   "the local context read with the random spatially-local error, a move +-45 deg off with\n"
                   "probability P (default 0.1). Runs seeds 1..N (default 100) of LCNP (ControlMap0 and the\n"
                   "contact maps, ControlMapB) and of the plain map (ControlMap0 alone) along the nominal path\n"
                   "(to the hole's top, then down), and of the behaviours of sec. 1.2.3: MoveDown, MoveRight and\n"
                   "MoveUpAndRight with its inhibition (behaviours, Figs. 1-8, 1-9) and Fig. 1-8's two alone\n"
                   "(move_down_right), and prints how many reach the hole's bottom within --budget actions\n"
                   "(default 60). --scene fig1-4b adds a step two points high on the floor between the start and\n"
                   "the hole (Fig. 1-4b as read from Fig. 1-9's behaviour). --out DIR draws six traces of each\n"
                   "(PNG and SVG).",
                   {{"--scene", 1}, {"--seeds", 1}, {"--budget", 1}, {"--position-error", 1}, {"--control-error", 1},
                    {"--no-context-error", 0}, {"--out", 1}, {"--json", 0}},
                   run});

} // namespace
