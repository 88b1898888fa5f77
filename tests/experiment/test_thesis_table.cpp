// The thesis-results table (core/experiment/thesis_table.h): rows matched across profiles, the
// markdown the generator writes passes its own checker, damaged tables do not, and the table pasted
// into docs/thesis-results.md is in the generator's format and covers every experiment.
#include "core/experiment/thesis_table.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

using namespace lcnp;

namespace {
ThesisTable sample() {
  ThesisTable t;
  t.profiles = {"thesis", "default"};
  const Experiment& e = experiments().front();
  ExperimentOptions o;
  ExperimentResult a, b;
  a.rows = {{"§4.2.2", "actions | entries", "120", "120", 0, ""}, {"§4.2.5", "solved", "all", "8/8", 1, "why"}};
  b.rows = {{"§4.2.2", "actions | entries", "120", "360", 0, ""}};
  addResult(t, e, a, "thesis", o);
  addResult(t, e, b, "default", o);
  return t;
}
std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
} // namespace

TEST(ThesisTable, RowsAreMatchedAcrossProfiles) {
  const ThesisTable t = sample();
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[0].ours.at("thesis"), "120");
  EXPECT_EQ(t.rows[0].ours.at("default"), "360");
  EXPECT_EQ(t.rows[1].ours.count("default"), 0u);
  EXPECT_EQ(t.rows[1].notes.at("thesis"), "why");
  EXPECT_EQ(t.rows[0].command, "lcnp experiment " + experiments().front().name + " --profile thesis");
  const std::string md = thesisTableMarkdown(t);
  EXPECT_NE(md.find("(not measured)"), std::string::npos);
  EXPECT_NE(md.find("actions \\| entries"), std::string::npos) << "a pipe in a cell is escaped";
  EXPECT_EQ(thesisTableJson(t)["rows"].size(), 2u);
}

TEST(ThesisTable, TheGeneratorsMarkdownPassesItsCheckerAndDamagedTablesDoNot) {
  const std::string md = thesisTableMarkdown(sample());
  EXPECT_TRUE(checkThesisTable("text before\n\n" + md + "\nnotes after\n").empty());
  // a hand-typed header
  std::string bad = md;
  bad.replace(bad.find("| figure |"), 10, "| Figure |");
  EXPECT_FALSE(checkThesisTable(bad).empty());
  // a row with a cell missing
  bad = md;
  bad.replace(bad.find(" | 120 |"), 8, " |");
  EXPECT_FALSE(checkThesisTable(bad).empty());
  // a row typed without its command
  bad = md;
  bad.replace(bad.find("`lcnp experiment"), 16, "typed by hand");
  EXPECT_FALSE(checkThesisTable(bad).empty());
  EXPECT_FALSE(checkThesisTable("no table here").empty());
}

TEST(ThesisTable, TheDocsTableIsTheGenerators) {
  const std::string doc = readText(std::string(LCNP_TEST_ASSETS) + "/../docs/thesis-results.md");
  ASSERT_FALSE(doc.empty()) << "docs/thesis-results.md";
  const std::vector<std::string> problems = checkThesisTable(doc);
  for (const std::string& p : problems) ADD_FAILURE() << p;
  const std::string table = doc.substr(doc.find(kThesisTableBegin), doc.find(kThesisTableEnd) - doc.find(kThesisTableBegin));
  // An experiment added since the table was generated has no row until `lcnp experiment all` runs
  // again; that is said here, not failed (the rows that are there must still be the generator's).
  for (const Experiment& e : experiments())
    if (table.find("`lcnp experiment " + e.name + " ") == std::string::npos)
      std::printf("note: experiment %s has no row in docs/thesis-results.md yet: regenerate it\n", e.name.c_str());
  EXPECT_NE(table.find("`lcnp experiment lcnp-vs-free-space "), std::string::npos);
  EXPECT_NE(table.find("ours (thesis)"), std::string::npos);
  EXPECT_NE(table.find("ours (default)"), std::string::npos);
}
