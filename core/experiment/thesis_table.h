#pragma once
// The thesis-results table (issue #15, docs/thesis-results.md): every experiment run under several
// parameter profiles, each ThesisRow beside the thesis's number, written as markdown and JSON by
// `lcnp experiment all`, and a checker that a pasted table is in the generator's format.
#include "core/experiment/experiment.h"

#include <nlohmann/json.hpp>

#include <map>
#include <string>
#include <vector>

namespace lcnp {

/// The marker lines around the generated table; the format number changes with the columns.
inline const char* const kThesisTableBegin = "<!-- thesis-table:begin format=1 -->";
inline const char* const kThesisTableEnd = "<!-- thesis-table:end -->";

struct ThesisTableRow {
  std::string experiment, figure, quantity, thesis;
  std::map<std::string, std::string> ours;  // profile → our value
  int seeds = 0;
  std::string command;                       // the command that measures it under the first profile
  std::map<std::string, std::string> notes;  // profile → the experiment's note (may be empty)
};

struct ThesisTable {
  std::vector<std::string> profiles;  // the "ours" columns, in order
  std::vector<ThesisTableRow> rows;
  std::map<std::string, double> seconds;  // profile → wall time of its experiments
  bool quick = false;
};

struct RunAllOptions {
  ExperimentOptions base;              // out_dir is the root: DIR/<profile>/<experiment>/
  std::vector<std::string> profiles;   // e.g. {"thesis", "default"}
};

/// Runs every registered experiment under each profile; rows matched by (experiment, figure, quantity).
ThesisTable runAllExperiments(const RunAllOptions& opt);
/// Adds one experiment's result under a profile (what runAllExperiments does for each).
void addResult(ThesisTable& t, const Experiment& e, const ExperimentResult& r, const std::string& profile,
               const ExperimentOptions& o);

/// The header line of the markdown table for these profiles.
std::string thesisTableHeader(const std::vector<std::string>& profiles);
/// The table between its marker lines (markdown).
std::string thesisTableMarkdown(const ThesisTable& t);
nlohmann::json thesisTableJson(const ThesisTable& t);
/// The problems with the table inside `markdown` (between the markers): missing markers, a header
/// that is not the generator's, rows with the wrong number of cells. Empty = in the generator's format.
std::vector<std::string> checkThesisTable(const std::string& markdown);

} // namespace lcnp
