#include "core/experiment/thesis_table.h"

#include "core/util/files.h"

#include <chrono>
#include <filesystem>
#include <sstream>

namespace lcnp {

namespace {

// A markdown cell: pipes escaped, line breaks flattened.
std::string cell(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '|') o += "\\|";
    else if (c == '\n' || c == '\r') o += ' ';
    else o += c;
  }
  return o;
}

// The cells of a markdown table line ("| a | b |" → {"a", "b"}), honouring "\|".
std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  bool started = false;
  for (size_t i = 0; i < line.size(); ++i) {
    if (line[i] == '\\' && i + 1 < line.size() && line[i + 1] == '|') {
      cur += "\\|";
      ++i;
    } else if (line[i] == '|') {
      if (started) {
        size_t a = cur.find_first_not_of(' '), b = cur.find_last_not_of(' ');
        out.push_back(a == std::string::npos ? "" : cur.substr(a, b - a + 1));
      }
      started = true;
      cur.clear();
    } else {
      cur += line[i];
    }
  }
  return out;
}

std::string commandOf(const Experiment& e, const std::string& profile, const ExperimentOptions& o) {
  std::string c = "lcnp experiment " + e.name + " --profile " + profile;
  if (o.seeds > 0) c += " --seeds " + std::to_string(o.seeds);
  if (o.quick) c += " --quick";
  return c;
}

} // namespace

void addResult(ThesisTable& t, const Experiment& e, const ExperimentResult& r, const std::string& profile,
               const ExperimentOptions& o) {
  for (const ThesisRow& row : r.rows) {
    ThesisTableRow* found = nullptr;
    for (ThesisTableRow& x : t.rows)
      if (x.experiment == e.name && x.figure == row.figure && x.quantity == row.quantity) found = &x;
    if (!found) {
      t.rows.push_back({e.name, row.figure, row.quantity, row.thesis, {}, row.seeds, commandOf(e, profile, o), {}});
      found = &t.rows.back();
    }
    found->ours[profile] = row.ours;
    if (!row.note.empty()) found->notes[profile] = row.note;
  }
}

ThesisTable runAllExperiments(const RunAllOptions& opt) {
  ThesisTable t;
  t.profiles = opt.profiles;
  t.quick = opt.base.quick;
  for (const std::string& p : opt.profiles) {
    const auto t0 = std::chrono::steady_clock::now();
    for (const Experiment& e : experiments()) {
      ExperimentOptions o = opt.base;
      o.profile = p;
      o.out_dir = opt.base.out_dir.empty() ? "" : opt.base.out_dir + "/" + p + "/" + e.name;
      if (o.log) o.log("[" + p + "] " + e.name);
      addResult(t, e, runExperiment(e, o), p, o);
    }
    t.seconds[p] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  return t;
}

std::string thesisTableHeader(const std::vector<std::string>& profiles) {
  std::string h = "| figure | quantity | thesis |";
  for (const std::string& p : profiles) h += " ours (" + p + ") |";
  return h + " seeds | command |";
}

std::string thesisTableMarkdown(const ThesisTable& t) {
  std::ostringstream o;
  o << kThesisTableBegin << "\n" << thesisTableHeader(t.profiles) << "\n|";
  for (size_t i = 0; i < t.profiles.size() + 5; ++i) o << " --- |";
  o << "\n";
  for (const ThesisTableRow& r : t.rows) {
    o << "| " << cell(r.figure) << " | " << cell(r.quantity) << " | " << cell(r.thesis) << " |";
    for (const std::string& p : t.profiles) {
      auto it = r.ours.find(p);
      o << " " << cell(it == r.ours.end() ? "(not measured)" : it->second) << " |";
    }
    o << " " << (r.seeds > 0 ? std::to_string(r.seeds) : "deterministic") << " | `" << cell(r.command) << "` |\n";
  }
  o << kThesisTableEnd << "\n";
  return o.str();
}

nlohmann::json thesisTableJson(const ThesisTable& t) {
  nlohmann::json rows = nlohmann::json::array();
  for (const ThesisTableRow& r : t.rows)
    rows.push_back({{"experiment", r.experiment}, {"figure", r.figure}, {"quantity", r.quantity}, {"thesis", r.thesis},
                    {"ours", r.ours}, {"seeds", r.seeds}, {"command", r.command}, {"notes", r.notes}});
  return {{"format", 1}, {"profiles", t.profiles}, {"quick", t.quick}, {"seconds", t.seconds}, {"rows", rows}};
}

std::vector<std::string> checkThesisTable(const std::string& markdown) {
  std::vector<std::string> problems;
  const size_t b = markdown.find(kThesisTableBegin), e = markdown.find(kThesisTableEnd);
  if (b == std::string::npos || e == std::string::npos || e < b) {
    problems.push_back(std::string("no table between '") + kThesisTableBegin + "' and '" + kThesisTableEnd + "'");
    return problems;
  }
  std::istringstream in(markdown.substr(b, e - b));
  std::string line;
  std::getline(in, line);  // the begin marker
  std::vector<std::string> lines;
  while (std::getline(in, line))
    if (!line.empty()) lines.push_back(line);
  if (lines.size() < 3) {
    problems.push_back("the table has no rows");
    return problems;
  }
  // The header names the profiles; it must be exactly what the generator writes for them.
  const std::vector<std::string> head = cells(lines[0]);
  std::vector<std::string> profiles;
  for (const std::string& h : head)
    if (h.rfind("ours (", 0) == 0 && h.size() > 7 && h.back() == ')') profiles.push_back(h.substr(6, h.size() - 7));
  if (profiles.empty() || lines[0] != thesisTableHeader(profiles))
    problems.push_back("header is not the generator's: '" + lines[0] + "' (expected e.g. '" +
                       thesisTableHeader({"thesis", "default"}) + "')");
  const size_t n = profiles.size() + 5;
  if (cells(lines[1]).size() != n) problems.push_back("the separator line has the wrong number of columns");
  for (size_t i = 2; i < lines.size(); ++i) {
    const std::vector<std::string> c = cells(lines[i]);
    if (c.size() != n) {
      problems.push_back("row " + std::to_string(i - 1) + " has " + std::to_string(c.size()) + " cells, not " +
                         std::to_string(n) + ": " + lines[i]);
      continue;
    }
    if (c.back().size() < 2 || c.back().front() != '`' || c.back().rfind("`lcnp experiment ", 0) != 0)
      problems.push_back("row " + std::to_string(i - 1) + " names no generating command: " + lines[i]);
  }
  return problems;
}

} // namespace lcnp
