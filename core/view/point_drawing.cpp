#include "core/view/point_drawing.h"

#include <algorithm>

namespace lcnp {

std::vector<std::array<int, 2>> contextWalls(int context) {
  std::vector<std::array<int, 2>> out;
  if (context < 0) return out;
  if (context & kPointPlusX) out.push_back({1, 0});
  if (context & kPointMinusX) out.push_back({-1, 0});
  if (context & kPointPlusY) out.push_back({0, 1});
  if (context & kPointMinusY) out.push_back({0, -1});
  return out;
}

namespace {
// The traces' colours (the studio and the browser draw with these).
std::string colourOf(PointMethod m) {
  switch (m) {
    case PointMethod::Lcnp: return "#1f77b4";
    case PointMethod::PlainMap: return "#ff7f0e";
    case PointMethod::Behaviours: return "#2ca02c";
    case PointMethod::MoveDownRight: return "#9467bd";
  }
  return "#000000";
}

std::string labelOf(PointMethod m) {
  switch (m) {
    case PointMethod::Lcnp: return "LCNP (local controllers)";
    case PointMethod::PlainMap: return "plain map (ControlMap0)";
    case PointMethod::Behaviours: return "behaviours (Figs. 1-8, 1-9)";
    case PointMethod::MoveDownRight: return "MoveDown + MoveRight (Fig. 1-8)";
  }
  return "";
}
} // namespace

PointDrawing drawPointScene(const std::string& name, const PointScene& scene,
                            const std::vector<std::pair<PointMethod, PointRun>>& runs) {
  PointDrawing d;
  d.scene = name;
  d.outline = scene.outline();
  d.start = {double(scene.start.x), double(scene.start.y)};
  d.start_radius = scene.start_radius;
  d.goal = {double(scene.goal().x), double(scene.goal().y)};
  d.nominal = {d.start, {double(scene.holeTop().x), double(scene.holeTop().y)}, d.goal};
  // The part of the scene the task lives in: the start's disc to a margin right of the hole, the
  // hole's bottom to above the start; widened to every trace.
  double x0 = scene.start.x - scene.start_radius - 3, x1 = scene.hole_width + 8;
  double y0 = -scene.hole_depth - 1.5, y1 = scene.start.y + scene.start_radius + 3;
  for (const auto& [m, r] : runs) {
    PointTrace t;
    t.method = pointMethodName(m);
    t.label = labelOf(m);
    t.colour = colourOf(m);
    t.success = r.success;
    t.steps = r.steps;
    for (LatticePoint p : r.trail) {
      t.points.push_back({p.x, p.y});
      x0 = std::min(x0, p.x - 2.0), x1 = std::max(x1, p.x + 2.0), y1 = std::max(y1, p.y + 2.0);
    }
    t.contexts = r.step_contexts;
    d.traces.push_back(std::move(t));
  }
  d.view = {std::max(x0, scene.xmin - 0.5), y0, std::min(x1, scene.xmax + 0.5), std::min(y1, scene.ymax + 0.5)};
  return d;
}

nlohmann::json toJson(const PointDrawing& d) {
  nlohmann::json traces = nlohmann::json::array();
  for (const PointTrace& t : d.traces)
    traces.push_back({{"method", t.method}, {"label", t.label}, {"colour", t.colour}, {"success", t.success}, {"steps", t.steps},
                      {"points", t.points}, {"contexts", t.contexts}});
  return {{"scene", d.scene},   {"view", d.view},       {"outline", d.outline}, {"start", d.start},
          {"start_radius", d.start_radius}, {"goal", d.goal}, {"nominal", d.nominal}, {"traces", traces},
          {"context_walls", {{"1", contextWalls(1)}, {"2", contextWalls(2)}, {"4", contextWalls(4)}, {"8", contextWalls(8)}}}};
}

} // namespace lcnp
