// lcnp experiment: the thesis's experiments, reproduced (core/experiment/experiment.h).
#include "app/lcnp/cli.h"
#include "app/lcnp/cli_session.h"
#include "core/experiment/experiment.h"
#include "core/util/error.h"

#include <chrono>
#include <cstdio>

using namespace lcnp;
using nlohmann::json;

namespace {

std::string names() {
  std::string s;
  for (const Experiment& e : experiments()) s += (s.empty() ? "" : ", ") + e.name;
  return s;
}

int experiment(const cli::Args& a) {
  if (a.has("--list")) {
    json list = json::array();
    for (const Experiment& e : experiments())
      list.push_back({{"name", e.name}, {"title", e.title}, {"thesis", e.thesis}, {"claim", e.claim}});
    if (a.json()) {
      cli::printJson({{"experiments", list}});
    } else {
      for (const Experiment& e : experiments())
        std::printf("%-20s %s (%s)\n", e.name.c_str(), e.title.c_str(), e.thesis.c_str());
    }
    return 0;
  }
  if (a.positional.size() != 1) throw InputError("", "", "expected one experiment name (" + names() + ") or --list");
  const Experiment* e = findExperiment(a.positional[0]);
  if (!e) throw InputError("", "", "unknown experiment '" + a.positional[0] + "' (experiments: " + names() + ")");
  ExperimentOptions o;
  o.out_dir = a.str("--out", "experiment-" + e->name);
  const long seeds = a.integer("--seeds", 0);
  if (seeds < 0 || seeds > 10000) throw InputError("", "", "--seeds expects a count from 1 to 10000");
  o.seeds = int(seeds);
  const long jobs = a.integer("--jobs", 0);
  if (jobs < 0 || jobs > 1024) throw InputError("", "", "--jobs expects a count from 1 to 1024");
  o.jobs = int(jobs);
  o.quick = a.has("--quick");
  o.profile = cli::profileFlag(a);
  if (!a.json() && !a.has("--quiet")) o.log = [](const std::string& line) { std::fprintf(stderr, "  %s\n", line.c_str()); };
  if (!a.json()) std::printf("%s — %s (%s)\n", e->name.c_str(), e->title.c_str(), e->thesis.c_str());
  auto t0 = std::chrono::steady_clock::now();
  ExperimentResult r = runExperiment(*e, o);
  const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (a.json()) {
    cli::printJson({{"name", r.name}, {"headline", r.headline}, {"figures", r.figures}, {"files", r.files},
                    {"thesis", e->thesis}, {"claim", e->claim}, {"seconds", sec}, {"profile", o.profile}});
  } else {
    std::printf("%s\nthesis: %s\nprofile %s; %.1f s; files in %s/\n", r.headline.c_str(), e->claim.c_str(),
                o.profile.c_str(), sec, o.out_dir.c_str());
  }
  return 0;
}

cli::Register reg({"experiment", "run one of the thesis's experiments (plots and figures)",
                   "usage: lcnp experiment NAME [--out DIR] [--seeds N] [--jobs J] [--profile NAME] [--quick] [--quiet] [--json]\n"
                   "       lcnp experiment --list [--json]\n\n"
                   "Experiments: free-space (Fig. 4-14), sampling (Figs. 4-12, 4-13), lcnp-vs-free-space\n"
                   "(§4.2.5), new-contexts (Fig. 4-32), improve (Figs. 4-35, 4-36), peg-in-hole (Figs. 5-10,\n"
                   "5-11). Writes PNG and SVG plots and result.json into DIR (default experiment-NAME) and\n"
                   "prints the headline figure next to the thesis's claim. --seeds overrides the experiment's\n"
                   "seed count, --quick runs the reduced version the tests use. --profile NAME runs it under a\n"
                   "parameter profile (default, thesis, calibrated); result.json names it.",
                   {{"--out", 1}, {"--seeds", 1}, {"--jobs", 1}, {"--quick", 0}, {"--profile", 1}, {"--quiet", 0}, {"--list", 0}, {"--json", 0}},
                   experiment});

} // namespace
