#include "core/experiment/exp_common.h"

#include "core/scene/scene_io.h"
#include "core/util/files.h"

#include <algorithm>
#include <map>
#include <set>

#include <filesystem>

namespace lcnp::exp {

std::vector<PlotSeries> sceneSeries(const Scene& s, double unit) {
  std::vector<PlotSeries> out;
  const Box2& w = s.workspace;
  PlotSeries border;
  border.style = SeriesStyle::Line;
  border.rgb = Rgb3{120, 120, 120};
  border.x = {w.xmin * unit, w.xmax * unit, w.xmax * unit, w.xmin * unit, w.xmin * unit};
  border.y = {w.ymin * unit, w.ymin * unit, w.ymax * unit, w.ymax * unit, w.ymin * unit};
  out.push_back(border);
  for (const Obstacle& o : s.obstacles) {
    PlotSeries p;
    p.style = SeriesStyle::Polygon;
    p.rgb = Rgb3{110, 110, 110};
    for (const Vec2& v : o.polygon.outer) p.x.push_back(v.x * unit), p.y.push_back(v.y * unit);
    out.push_back(p);
  }
  if (!out.empty() && out.size() > 1) out[1].name = "obstacles";
  return out;
}

PlotSeries outlineAt(const Polygon& objectLocal, const Pose2& pose, const std::string& name, Rgb3 rgb, double unit) {
  PlotSeries p;
  p.name = name;
  p.style = SeriesStyle::Polygon;
  p.rgb = rgb;
  for (const Vec2& v : objectLocal.outer) {
    Vec2 t = transformPoint(pose, v);
    p.x.push_back(t.x * unit);
    p.y.push_back(t.y * unit);
  }
  return p;
}

PlotSeries trailSeries(const std::vector<Pose2>& trail, const std::string& name, double unit) {
  PlotSeries p;
  p.name = name;
  p.style = SeriesStyle::Line;
  for (const Pose2& q : trail) p.x.push_back(q.x * unit), p.y.push_back(q.y * unit);
  return p;
}

std::string outBase(const ExperimentOptions& o, const std::string& base) {
  if (o.out_dir.empty()) return "";
  std::filesystem::create_directories(o.out_dir);
  return o.out_dir + "/" + base;
}

void savePlot(const ExperimentOptions& o, const Plot& p, const std::string& base, std::vector<std::string>& files) {
  const std::string b = outBase(o, base);
  if (b.empty()) return;
  for (const std::string& f : writePlot(p, b)) files.push_back(f);
}

void say(const ExperimentOptions& o, const std::string& line) {
  if (o.log) o.log(line);
}

int seedsOr(const ExperimentOptions& o, int def, int quick_def) { return o.seeds > 0 ? o.seeds : o.quick ? quick_def : def; }

std::vector<std::pair<std::string, std::string>> librarySample(int per_label, std::vector<std::string> scenes) {
  if (scenes.empty()) scenes = listEnvironments();
  std::vector<std::pair<std::string, std::string>> out;
  for (const std::string& name : scenes) {
    const Scene sc = loadScene(resolveScenePath(name));
    std::map<std::string, int> taken;
    for (const Task& t : sc.tasks)
      if (taken[t.label]++ < per_label) out.push_back({name, t.id});
  }
  return out;
}

std::vector<BatchCombo> sampleCombos(BatchSpec& spec, const std::vector<std::pair<std::string, std::string>>& sample) {
  const std::set<std::pair<std::string, std::string>> in_sample(sample.begin(), sample.end());
  spec.scenes.clear();
  for (const auto& st : sample)
    if (std::find(spec.scenes.begin(), spec.scenes.end(), st.first) == spec.scenes.end()) spec.scenes.push_back(st.first);
  std::vector<BatchCombo> combos;
  for (const BatchCombo& c : enumerateCombos(spec))
    if (in_sample.count({c.scene, c.task})) combos.push_back(c);
  return combos;
}

std::string sameUnderEveryProfile(const std::string& why) { return "the same under every profile: " + why; }

std::string withNote(const std::string& note, const std::string& more) {
  if (note.empty()) return more;
  if (more.empty()) return note;
  return note + "; " + more;
}

} // namespace lcnp::exp
