#pragma once
// Runs one experiment in its quick mode into a fresh temp folder and checks what every experiment
// must do: answer under its name with a headline, write each plot as PNG and SVG, and save the same
// figures and profile in result.json. Shared by the thesis-experiment and mechanism tests.
#include "core/experiment/experiment.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

namespace lcnp::testing {

inline ExperimentResult runQuickChecked(const std::string& name, const std::string& profile = "default") {
  const Experiment* e = findExperiment(name);
  EXPECT_NE(e, nullptr) << name;
  if (!e) return {};
  ExperimentOptions o;
  o.quick = true;
  o.profile = profile;
  auto dir = std::filesystem::temp_directory_path() /
             ("lcnp-expt-" + name + "-" + profile + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  o.out_dir = dir.string();
  ExperimentResult r = runExperiment(*e, o);
  std::printf("[%s] %s\n", name.c_str(), r.headline.c_str());
  EXPECT_EQ(r.name, name);
  EXPECT_FALSE(r.headline.empty());
  bool png = false, svg = false;
  for (const std::string& f : r.files) {
    EXPECT_TRUE(std::filesystem::exists(f)) << f;
    png |= f.size() > 4 && f.substr(f.size() - 4) == ".png";
    svg |= f.size() > 4 && f.substr(f.size() - 4) == ".svg";
  }
  EXPECT_TRUE(png && svg) << "a plot in both formats";
  const nlohmann::json saved = nlohmann::json::parse(std::ifstream(o.out_dir + "/result.json"));
  EXPECT_EQ(saved["name"], name);
  EXPECT_EQ(saved["figures"], r.figures);
  EXPECT_EQ(saved["profile"], profile);
  EXPECT_EQ(saved["rows"].size(), r.rows.size());
  return r;
}

} // namespace lcnp::testing
