// The car's k–δ studies (§3.3.2 Fig. 3-11, §4.3.1 Fig. 4-39).
//   Fig. 3-11: the holonomic path (infeasible for the car), then backchained paths with sequence
//   tables of k = 1, 2, 3 actions at one δ. The analytic shots are off, so the path comes from the
//   table alone; smoothness is counted as steering changes and reversals per metre.
//   Fig. 4-39: R_max from 0 up: the k that chooseSequenceTable settles on (the smallest k reaching as
//   many neighbouring cells as any k ≤ k_max), the cells it reaches, and the backchained path.
#include "core/car/car_run.h"
#include "core/experiment/exp_common.h"

#include <cmath>
#include <cstdio>

namespace lcnp::exp {

namespace {

struct PathShape {
  bool found = false;
  double length = 0;
  int reversals = 0, steering_changes = 0, actions = 0;
  double heading_change_deg = 0;  // Σ |Δθ| along the path
  std::vector<Pose2> poses;
  double ms = 0;
  nlohmann::json json() const {
    const double per = length > 0 ? 1.0 / length : 0.0;
    return {{"found", found},
            {"length_m", length},
            {"reversals", reversals},
            {"steering_changes", steering_changes},
            {"actions", actions},
            {"steering_changes_per_m", steering_changes * per},
            {"heading_change_deg_per_m", heading_change_deg * per},
            {"ms", ms}};
  }
};

PathShape shapeOf(const CarCollider& col, const SequenceTable& table, const CarScene& scene, const BackchainOptions& bo) {
  PathShape s;
  const CarPlan p = backchainPlan(col, table, scene.start, scene.goal, bo);
  s.ms = p.ms;
  if (!p.found) return s;
  s.found = true;
  s.length = p.length;
  s.reversals = p.reversals;
  const std::vector<int> acts = planActions(table, p);
  s.actions = int(acts.size());
  for (size_t i = 1; i < acts.size(); ++i) s.steering_changes += table.actions[size_t(acts[i])].phi != table.actions[size_t(acts[i - 1])].phi;
  s.poses = planPoses(table, p);
  for (size_t i = 1; i < s.poses.size(); ++i) s.heading_change_deg += std::abs(radToDeg(wrapPi(s.poses[i].theta - s.poses[i - 1].theta)));
  return s;
}

std::vector<PlotSeries> carSceneSeries(const CarScene& sc) {
  std::vector<PlotSeries> out;
  PlotSeries border;
  border.rgb = Rgb3{120, 120, 120};
  const Box2& w = sc.workspace;
  border.x = {w.xmin, w.xmax, w.xmax, w.xmin, w.xmin};
  border.y = {w.ymin, w.ymin, w.ymax, w.ymax, w.ymin};
  out.push_back(border);
  bool first = true;
  for (const Polygon& o : sc.obstaclePolygons()) {
    PlotSeries p;
    p.style = SeriesStyle::Polygon;
    p.rgb = Rgb3{110, 110, 110};
    if (first) p.name = "obstacles";
    first = false;
    for (const Vec2& v : o.outer) p.x.push_back(v.x), p.y.push_back(v.y);
    out.push_back(p);
  }
  return out;
}

PlotSeries poseLine(const std::vector<Pose2>& ps, const std::string& name) {
  PlotSeries s;
  s.name = name;
  for (const Pose2& q : ps) s.x.push_back(q.x), s.y.push_back(q.y);
  return s;
}

} // namespace

ExperimentResult carKDelta(const ExperimentOptions& o) {
  ExperimentResult r;
  // The car's controllers and backchaining take the car scene's own parameters (CarParams), none of
  // the pushing parameters a profile sets.
  const std::string kCarProfileNote = sameUnderEveryProfile(
      "the car domain (§4.3) has no pushing parameters; its k, delta and R_max come from the car scenes");
  const std::vector<std::string> scenes = o.quick ? std::vector<std::string>{"parallel-park"}
                                                  : std::vector<std::string>{"parallel-park", "garage", "wall-gap", "corner"};
  const CarOptions defaults;
  const double cell_xy = defaults.cell_xy, cell_theta = defaults.cell_theta;
  const int kmax = o.quick ? 3 : 4;
  nlohmann::json fig311 = nlohmann::json::object(), fig439 = nlohmann::json::object();
  double smooth_k1 = 0, smooth_kmax = 0;
  int rev_k1 = 0, rev_kmax = 0, both_found = 0;
  double len_k1 = 0, len_kmax = 0;
  std::vector<int> k_by_rmax;  // over the first scene
  for (const std::string& name : scenes) {
    const CarScene sc = loadCarScene(resolveCarScenePath(name));
    const CarCollider col(sc.car, sc.obstaclePolygons(), sc.workspace);
    const double delta = chooseDelta(sc.car, cell_xy, cell_theta);
    BackchainOptions bo;
    bo.cell_xy = cell_xy;
    bo.cell_theta = cell_theta;
    bo.rmax = defaults.rmax;
    bo.shot_every = 0;  // the table alone makes the path
    // Fig. 3-11a: the holonomic path.
    CarOptions ho;
    ho.track = false;
    ho.cancel = {};
    const CarRunResult hol = runCarScene(sc, ho);
    Plot p;
    p.title = "Backchaining with longer action sequences: " + name + " (Fig. 3-11)";
    p.x_label = "x (m)";
    p.y_label = "y (m)";
    p.equal_aspect = true;
    p.series = carSceneSeries(sc);
    if (hol.holonomic.found) p.series.push_back(poseLine(hol.holonomic_waypoints, "holonomic path (a)"));
    nlohmann::json by_k = nlohmann::json::array();
    PathShape first, last;
    for (int k = 1; k <= 3; ++k) {
      const SequenceTable t = buildSequenceTable(sc.car, k, delta, defaults.rmax, cell_xy, cell_theta);
      const PathShape s = shapeOf(col, t, sc, bo);
      nlohmann::json j = s.json();
      j["k"] = k;
      j["table_size"] = t.seqs.size();
      j["coverage"] = t.coverage;
      by_k.push_back(j);
      if (s.found) p.series.push_back(poseLine(s.poses, "k = " + std::to_string(k)));
      if (k == 1) first = s;
      last = s;
      say(o, name + " k=" + std::to_string(k) + ": " + j.dump());
    }
    savePlot(o, p, "kdelta_paths_" + name, r.files);
    if (first.found && last.found) {
      ++both_found;
      smooth_k1 += first.steering_changes / first.length;
      smooth_kmax += last.steering_changes / last.length;
      rev_k1 += first.reversals;
      rev_kmax += last.reversals;
      len_k1 += first.length;
      len_kmax += last.length;
    }
    fig311[name] = {{"delta_t", delta}, {"holonomic_cells", hol.holonomic.found ? int(hol.holonomic.cells.size()) : 0}, {"by_k", by_k}};
    // Fig. 4-39: R_max against the k chosen.
    nlohmann::json by_r = nlohmann::json::array();
    for (int rmax = 0; rmax <= 4; ++rmax) {
      SequenceSpec spec;
      spec.cell_xy = cell_xy;
      spec.cell_theta = cell_theta;
      spec.rmax = rmax;
      spec.kmax = kmax;
      const std::shared_ptr<const SequenceTable> t = sharedSequenceTable(sc.car, spec);
      BackchainOptions b2 = bo;
      b2.rmax = rmax;
      b2.shot_every = BackchainOptions{}.shot_every;  // the planner as `lcnp car` runs it, shots on
      const PathShape s = shapeOf(col, *t, sc, b2);
      nlohmann::json j = s.json();
      j["rmax"] = rmax;
      j["k"] = t->k;
      j["delta_t"] = t->delta_t;
      j["coverage"] = t->coverage;
      j["table_size"] = t->seqs.size();
      by_r.push_back(j);
      if (name == scenes.front()) k_by_rmax.push_back(t->k);
    }
    fig439[name] = by_r;
  }
  // Fig. 4-39's chart over the first scene: k chosen and neighbouring cells reached against R_max.
  Plot q;
  q.title = "k chosen and cells reached against R_max: " + scenes.front() + " (Fig. 4-39)";
  q.x_label = "R_max (reversals allowed)";
  q.y_label = "k  /  neighbouring cells reached / 26 x 5";
  PlotSeries ks, cov, rev;
  ks.name = "k chosen";
  cov.name = "cells reached (of 26) / 26 x 5";
  rev.name = "reversals of the path";
  ks.style = cov.style = rev.style = SeriesStyle::LineMarkers;
  for (const auto& j : fig439[scenes.front()]) {
    const double x = j["rmax"].get<int>();
    ks.x.push_back(x), ks.y.push_back(j["k"].get<int>());
    cov.x.push_back(x), cov.y.push_back(5.0 * j["coverage"].get<int>() / 26);
    rev.x.push_back(x), rev.y.push_back(j["found"].get<bool>() ? j["reversals"].get<int>() : -1);
  }
  q.series = {ks, cov, rev};
  savePlot(o, q, "kdelta_rmax", r.files);
  // Fig. 3-11's chart: steering changes per metre against k, one line per scene.
  Plot c;
  c.title = "Smoothness against the sequence length k (Fig. 3-11)";
  c.x_label = "k (actions per sequence)";
  c.y_label = "steering changes per metre";
  for (const std::string& name : scenes) {
    PlotSeries s;
    s.name = name;
    s.style = SeriesStyle::LineMarkers;
    for (const auto& j : fig311[name]["by_k"])
      if (j["found"].get<bool>()) s.x.push_back(j["k"].get<int>()), s.y.push_back(j["steering_changes_per_m"].get<double>());
    c.series.push_back(s);
  }
  savePlot(o, c, "kdelta_smoothness", r.files);
  if (both_found) smooth_k1 /= both_found, smooth_kmax /= both_found;
  std::string ks_text;
  for (size_t i = 0; i < k_by_rmax.size(); ++i) ks_text += (i ? ", " : "") + std::to_string(k_by_rmax[i]);
  r.figures = {{"fig_3_11", fig311}, {"fig_4_39", fig439}, {"scenes", scenes}, {"kmax", kmax},
               {"steering_changes_per_m_k1", smooth_k1}, {"steering_changes_per_m_k3", smooth_kmax},
               {"reversals_k1", rev_k1}, {"reversals_k3", rev_kmax}, {"length_m_k1", len_k1}, {"length_m_k3", len_kmax},
               {"k_by_rmax", k_by_rmax}};
  char h[300];
  std::snprintf(h, sizeof h,
                "steering changes per metre k=1 %.2f -> k=3 %.2f (reversals %d -> %d, %d scenes); k chosen for R_max 0..4 on %s: %s",
                smooth_k1, smooth_kmax, rev_k1, rev_kmax, both_found, scenes.front().c_str(), ks_text.c_str());
  r.headline = h;
  char ours[200];
  std::snprintf(ours, sizeof ours, "k=1 -> k=3: reversals %d -> %d, length %.1f -> %.1f m, steering changes/m %.2f -> %.2f",
                rev_k1, rev_kmax, len_k1, len_kmax, smooth_k1, smooth_kmax);
  r.rows.push_back({"§3.3.2, Fig. 3-11", "backchained paths as the sequence length k grows (shots off, " +
                        std::to_string(both_found) + " car scenes)",
                    "longer sequences give smoother paths (pictures, no number)", ours, 0,
                    withNote("fewer reversals and shorter paths; steering changes per metre do not fall (the k = 1 table's "
                             "merged outcomes already avoid the thrashing of Fig. 4-38)",
                             kCarProfileNote)});
  r.rows.push_back({"§4.3.1, Fig. 4-39", "k chosen for R_max = 0..4 (" + scenes.front() + ")",
                    "low R_max: short paths (2) set k and delta; high R_max: paths like 1 (no number)", ks_text, 0,
                    withNote("k = the smallest reaching as many neighbouring cells as any k <= " + std::to_string(kmax),
                             kCarProfileNote)});
  return r;
}

} // namespace lcnp::exp
