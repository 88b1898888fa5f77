// Accessibility (§4.2.7, Fig. 4-33) in path improvement: verify a task's path, try from every cell
// of its trouble segments whether the path's next cell is reached within T = 10 pushes under the
// error models, and compare the improvement loop marking every trouble cell (way 1) with marking
// only the inaccessible ones. Reported: the accessible fraction (the thesis: always, T ≤ 10) and
// the trouble segments before and after under each marking.
#include "core/experiment/exp_common.h"
#include "core/session/session.h"

#include <cstdio>

namespace lcnp::exp {

ExperimentResult accessibilityStudy(const ExperimentOptions& o) {
  ExperimentResult r;
  std::vector<std::pair<std::string, std::string>> tasks = {{"gap", "tri-through-gap"}};
  if (!o.quick) {
    tasks.push_back({"gap", "bar-through-gap"});
    tasks.push_back({"clutter", "c-l"});
    tasks.push_back({"wall-sequence", "wall-2"});
    tasks.push_back({"peg-in-hole", "insert"});
  }
  ImproveOptions plain;
  plain.rounds = o.quick ? 1 : 2;
  plain.seeds = seedsOr(o, 6, 3);
  ImproveOptions access = plain;
  access.accessibility = true;
  nlohmann::json per_task = nlohmann::json::array();
  int pairs = 0, accessible = 0, before = 0, after_plain = 0, after_access = 0, marked_plain = 0, marked_access = 0;
  Plot bars;
  bars.title = "Trouble segments before and after improvement (sec. 4.2.7, Fig. 4-33)";
  bars.y_label = "trouble segments";
  PlotSeries b0, bp, ba;
  b0.name = "round 0";
  bp.name = "final, every trouble cell marked";
  ba.name = "final, inaccessible cells marked";
  b0.style = bp.style = ba.style = SeriesStyle::Bars;
  for (size_t t = 0; t < tasks.size(); ++t) {
    const auto& [scene, task] = tasks[t];
    auto improve = [&](const ImproveOptions& io) {
      Session s;
      s.loadScene(scene);
      s.setProfile(o.profile);
      s.selectTask(task);
      return s.improve(io);
    };
    const ImproveReport a = improve(plain), b = improve(access);
    auto marked = [](const ImproveReport& rep) {
      int n = 0;
      for (uint8_t m : rep.marks) n += m != kMarkNone;
      return n;
    };
    const ImproveRound& r0 = b.rounds.front();
    const int t0 = int(r0.trouble_segments.size());
    const int ta = int(a.rounds[size_t(a.final_round)].trouble_segments.size());
    const int tb = int(b.rounds[size_t(b.final_round)].trouble_segments.size());
    before += t0, after_plain += ta, after_access += tb;
    pairs += r0.access_pairs, accessible += r0.access_accessible;
    marked_plain += marked(a), marked_access += marked(b);
    per_task.push_back({{"task", scene + "/" + task},
                        {"trouble_round0", t0},
                        {"access_pairs", r0.access_pairs},
                        {"access_accessible", r0.access_accessible},
                        {"plain", {{"final_round", a.final_round}, {"trouble_final", ta}, {"marked_cells", marked(a)},
                                   {"success_final", a.rounds[size_t(a.final_round)].success_rate}, {"stop", a.stop_reason}}},
                        {"accessibility", {{"final_round", b.final_round}, {"trouble_final", tb}, {"marked_cells", marked(b)},
                                           {"success_final", b.rounds[size_t(b.final_round)].success_rate}, {"stop", b.stop_reason}}}});
    say(o, per_task.back().dump());
    bars.categories.push_back(task);
    b0.x.push_back(double(t)), b0.y.push_back(t0);
    bp.x.push_back(double(t)), bp.y.push_back(ta);
    ba.x.push_back(double(t)), ba.y.push_back(tb);
  }
  bars.series = {b0, bp, ba};
  savePlot(o, bars, "accessibility_trouble", r.files);
  const double frac = pairs ? double(accessible) / pairs : 1.0;
  r.figures = {{"tasks", per_task}, {"pairs", pairs}, {"accessible", accessible}, {"accessible_fraction", frac},
               {"trouble_round0", before}, {"trouble_final_plain", after_plain}, {"trouble_final_accessibility", after_access},
               {"marked_plain", marked_plain}, {"marked_accessibility", marked_access}, {"T", access.access.max_pushes},
               {"trials", access.access.trials}, {"seeds_per_round", plain.seeds}, {"rounds", plain.rounds}};
  char h[300];
  std::snprintf(h, sizeof h,
                "%d of %d trouble-cell -> next-cell pairs accessible within %d pushes (%.0f%%); trouble segments %d -> %d "
                "(every cell marked, %d cells) vs %d (inaccessible cells marked, %d cells)",
                accessible, pairs, access.access.max_pushes, 100 * frac, before, after_plain, marked_plain, after_access,
                marked_access);
  r.headline = h;
  char ours[200];
  std::snprintf(ours, sizeof ours, "%.0f%% (%d of %d pairs, %d trials each)", 100 * frac, accessible, pairs, access.access.trials);
  r.rows.push_back({"§4.2.7, Fig. 4-33", "adjacent cells accessible within T <= 10 pushes (trouble-segment cells)",
                    "100% (always, in the examples tried)", ours, access.access.trials,
                    "a neighbour 3.6 mm away is aimed at through the 1 cm sensing ball (a likely cause, not separated out)"});
  std::snprintf(ours, sizeof ours, "%d -> %d (all marked) / %d (inaccessible marked)", before, after_plain, after_access);
  r.rows.push_back({"§4.2.7", "trouble segments before -> after improvement, " + std::to_string(tasks.size()) + " library tasks",
                    "replanning moves the trouble spots; does not always converge", ours, plain.seeds, ""});
  return r;
}

} // namespace lcnp::exp
