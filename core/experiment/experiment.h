#pragma once
// The thesis's experiments, reproduced (issue #5): each registered once, run from the CLI
// (`lcnp experiment NAME`) and from the tests (with `quick`: fewer seeds and tasks).
#include <nlohmann/json.hpp>

#include <functional>
#include <string>
#include <vector>

namespace lcnp {

struct ExperimentOptions {
  std::string out_dir;   // plots and result.json go here; empty = write no files
  int seeds = 0;         // 0 = the experiment's default
  bool quick = false;    // reduced mode for the tests: fewer seeds, tasks and settings
  int jobs = 0;          // threads for batch parts; 0 = every core
  std::function<void(const std::string&)> log;  // progress lines (may be empty)
  std::string profile = "default";  // the parameter profile the runs use (issue #15); named in every result
};

/// One line of the thesis-results table (docs/thesis-results.md): a number the thesis reports and ours
/// for the same quantity, measured by the experiment that returns it.
struct ThesisRow {
  std::string figure;    // where the thesis reports it, e.g. "§4.2.6, Fig. 4-32"
  std::string quantity;  // what is compared, e.g. "walls after which no new controller appears"
  std::string thesis;    // the thesis's number as it states it, e.g. "about 3"
  std::string ours;      // our measured value with its unit, e.g. "3"
  int seeds = 0;         // seeds behind `ours` (0 = deterministic)
  std::string note;      // the measured reason when ours differs from the thesis (may be empty)
};

struct ExperimentResult {
  std::string name;
  nlohmann::json figures = nlohmann::json::object();  // the numbers behind the plots
  std::vector<std::string> files;                      // plots and result.json written
  std::string headline;                                 // one line: the figure to compare with the thesis
  std::vector<ThesisRow> rows;                          // its lines of the thesis-results table
};

struct Experiment {
  std::string name;     // CLI name, e.g. "new-contexts"
  std::string title;    // e.g. "New contexts vs wall number"
  std::string thesis;   // the section and figures reproduced, e.g. "§4.2.6, Fig. 4-32"
  std::string claim;    // what the thesis reports, to compare with
  std::function<ExperimentResult(const ExperimentOptions&)> run;
};

/// Every experiment, in the order.
const std::vector<Experiment>& experiments();
/// nullptr when unknown.
const Experiment* findExperiment(const std::string& name);
/// Runs one; writes result.json (name, figures, headline, files) into out_dir when it is set.
ExperimentResult runExperiment(const Experiment& e, const ExperimentOptions& opt);

} // namespace lcnp
