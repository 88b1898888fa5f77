// [SECTION] the point robot (§1.2, Fig. 1-17, §1.2.3): opening "point:NAME", the point view (the
// floor with its hole, Fig. 1-4b's step, the start disc, the nominal path, the traces of LCNP, the
// plain map and the behaviours, LCNP's context at the scrubbed step) and its side panel. The scene
// and the runs go through the Session (EngineAdapter::openPoint, point_run); the drawing is
// core/view's drawPointScene.
#include "core/util/error.h"
#include "core/view/format.h"
#include "core/view/triangulate.h"
#include "ui/gl.h"
#include "ui/studio.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace lcnp::ui {
namespace {

ImU32 role(Role r, float alpha = 1.0f) { return packRgba(roleColour(r), alpha); }

// "#rrggbb" (core/view's trace colours) → ImGui colour
ImU32 hexColour(const std::string& h, float alpha = 1.0f) {
  unsigned r = 0, g = 0, b = 0;
  if (h.size() == 7) std::sscanf(h.c_str() + 1, "%02x%02x%02x", &r, &g, &b);
  return IM_COL32(r, g, b, int(alpha * 255));
}

std::string contextText(int c) {
  if (c < 0) return "none read";
  std::string s;
  for (auto [bit, name] : {std::pair{1, "+x"}, {2, "-x"}, {4, "+y"}, {8, "-y"}})
    if (c & bit) s += std::string(s.empty() ? "" : " ") + name;
  return s.empty() ? "free" : s;
}

} // namespace

bool Studio::openPoint(const std::string& ref, std::string* error) {
  try {
    engine_.openPoint(ref);
    auto snap = engine_.snapshot();
    if (snap->domain != SessionDomain::Point || !snap->point_scene) throw InputError(ref, "", "the Session did not take the point scene");
    leaveEditor();
    car_mode_ = false;
    car_scene_.reset();
    point_mode_ = true;
    point_scrub_ = -1;
    point_view_.scale = 0;
    point_drawing_runs_ = nullptr;
    dirty_ = false;
    file_.clear();
    tab_request_ = int(PanelTab::Run);
    status_ = "opened the point robot's scene " + snap->point_scene_name + "  (Run the point robot in the side panel)";
    return true;
  } catch (const std::exception& e) {
    if (error) *error = e.what();
    status_ = std::string("open failed: ") + e.what();
    return false;
  }
}

bool Studio::runPointRobot(int seed) {
  if (!point_mode_) {
    status_ = "point_run is for the point robot: open point:fig1-3 or point:fig1-4b";
    return false;
  }
  point_seed_ = seed;
  point_scrub_ = -1;
  engine_.runPoint(seed, point_budget_);
  status_ = "point robot: running seed " + std::to_string(seed);
  return true;
}

int Studio::pointSteps() const {
  int n = 0;
  if (auto runs = engine_.snapshot()->point_runs)
    for (const auto& mr : *runs) n = std::max(n, int(mr.second.trail.size()) - 1);
  return n;
}

void Studio::pointScrubTo(int step) { point_scrub_ = step < 0 || step >= pointSteps() ? -1 : step; }
int Studio::pointScrub() const { return point_scrub_ < 0 ? pointSteps() : point_scrub_; }

void Studio::pointView() {
  const ImGuiWindowFlags flags = ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse | ImGuiWindowFlags_NoBackground |
                                 (settings_.layout == Layout::Free ? 0 : ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize |
                                                                             ImGuiWindowFlags_NoCollapse);
  if (!ImGui::Begin("Point robot", nullptr, flags)) {
    ImGui::End();
    return;
  }
  point_frame_ = frame_no_;
  auto snap = engine_.snapshot();
  if (!snap->point_scene) {
    ImGui::TextDisabled("no point scene");
    ImGui::End();
    return;
  }
  static const std::vector<std::pair<PointMethod, PointRun>> none;
  if (point_drawing_runs_ != snap->point_runs.get() || point_drawing_.scene != snap->point_scene_name) {
    point_drawing_ = drawPointScene(snap->point_scene_name, *snap->point_scene, snap->point_runs ? *snap->point_runs : none);
    point_drawing_runs_ = snap->point_runs.get();
    point_view_.scale = 0;
    if (snap->point_runs) status_ = "point robot (" + snap->point_scene_name + ", seed " + std::to_string(point_seed_) + "): " + snap->message;
  }
  const PointDrawing& d = point_drawing_;
  ImDrawList* dl = ImGui::GetWindowDrawList();
  View2D& v = point_view_;
  const float lh = 2 * (ImGui::GetTextLineHeight() + 6) + 8;
  v.origin = ImGui::GetCursorScreenPos();
  v.size = ImGui::GetContentRegionAvail();
  v.size.x = std::max(v.size.x, 50.0f);
  v.size.y = std::max(v.size.y - lh, 50.0f);
  ImGui::InvisibleButton("point-canvas", v.size);
  const Box2 box{d.view[0], d.view[1], d.view[2], d.view[3]};
  if (v.scale == 0) v.fit(box);
  dl->PushClipRect(v.origin, {v.origin.x + v.size.x, v.origin.y + v.size.y}, true);
  dl->AddRectFilled(v.origin, {v.origin.x + v.size.x, v.origin.y + v.size.y}, role(Role::Table));
  // the lattice points
  if (v.scale >= 6)
    for (int x = int(std::ceil(box.xmin)); x <= box.xmax; ++x)
      for (int y = int(std::ceil(box.ymin)); y <= box.ymax; ++y)
        dl->AddCircleFilled(v.toScreen({double(x), double(y)}), 1.2f, IM_COL32(0, 0, 0, 40));
  // the obstacle (floor, hole, step), filled by triangles
  {
    Polygon p;
    for (const auto& q : d.outline) p.outer.push_back({q[0], q[1]});
    normalizeOrientation(p);
    const ImVec2 uv = ImGui::GetFontTexUvWhitePixel();
    const std::vector<Triangle2> tris = triangulate(p);
    dl->PrimReserve(int(tris.size() * 3), int(tris.size() * 3));
    for (const Triangle2& t : tris)
      for (int k = 0; k < 3; ++k) {
        dl->PrimWriteIdx(ImDrawIdx(dl->_VtxCurrentIdx));
        dl->PrimWriteVtx(v.toScreen(t[size_t(k)]), uv, role(Role::Obstacle));
      }
    std::vector<ImVec2> s;
    for (Vec2 q : p.outer) s.push_back(v.toScreen(q));
    dl->AddPolyline(s.data(), int(s.size()), role(Role::Workspace), ImDrawFlags_Closed, 1.5f);
  }
  // the start's uncertainty disc and the goal
  const ImVec2 sc = v.toScreen({d.start[0], d.start[1]});
  dl->AddCircleFilled(sc, float(d.start_radius * v.scale), role(Role::StartGhost), 48);
  dl->AddCircle(sc, float(d.start_radius * v.scale), role(Role::StartGhost, 1.0f), 48, 2.0f);
  const ImVec2 gc = v.toScreen({d.goal[0], d.goal[1]});
  const float half = float(0.4 * v.scale);
  dl->AddRectFilled({gc.x - half, gc.y - half}, {gc.x + half, gc.y + half}, role(Role::GoalGhost, 1.0f));
  // the nominal path, dashed
  for (size_t i = 0; i + 1 < d.nominal.size(); ++i) {
    const Vec2 a{d.nominal[i][0], d.nominal[i][1]}, b{d.nominal[i + 1][0], d.nominal[i + 1][1]};
    const double len = norm(b - a);
    const int dashes = std::max(1, int(len * v.scale / 12));
    for (int k = 0; k < dashes; k += 1) {
      const Vec2 p0 = a + (b - a) * (double(k) / dashes), p1 = a + (b - a) * ((k + 0.6) / dashes);
      dl->AddLine(v.toScreen(p0), v.toScreen(p1), role(Role::Path), 2.0f);
    }
  }
  for (const auto& q : d.nominal) dl->AddCircleFilled(v.toScreen({q[0], q[1]}), 4.0f, role(Role::Path));
  // the traces up to the scrubbed step, slightly apart so overlapping ones stay visible
  const int at = point_scrub_;
  const double spread = 0.12;
  for (size_t i = 0; i < d.traces.size(); ++i) {
    const PointTrace& t = d.traces[i];
    const double off = (double(i) - (double(d.traces.size()) - 1) / 2) * spread;
    const int n = at < 0 ? int(t.points.size()) - 1 : std::min(at, int(t.points.size()) - 1);
    std::vector<ImVec2> s;
    for (int k = 0; k <= n; ++k) s.push_back(v.toScreen({t.points[size_t(k)][0] + off, t.points[size_t(k)][1] + off}));
    if (s.size() >= 2) dl->AddPolyline(s.data(), int(s.size()), hexColour(t.colour), 0, 2.5f);
    if (!s.empty()) {
      dl->AddCircleFilled(s.back(), 5.0f, hexColour(t.colour));
      if (!t.success && n == int(t.points.size()) - 1) {
        dl->AddLine({s.back().x - 7, s.back().y - 7}, {s.back().x + 7, s.back().y + 7}, hexColour(t.colour), 2.5f);
        dl->AddLine({s.back().x + 7, s.back().y - 7}, {s.back().x - 7, s.back().y + 7}, hexColour(t.colour), 2.5f);
      }
    }
  }
  // LCNP's context at the step: its point boxed, the neighbours the context marks as walls boxed in red
  std::string ctx_line;
  for (const PointTrace& t : d.traces) {
    if (t.method != "lcnp" || t.points.empty()) continue;
    const int n = at < 0 ? int(t.points.size()) - 1 : std::min(at, int(t.points.size()) - 1);
    const int c = n < int(t.contexts.size()) ? t.contexts[size_t(n)] : -1;
    auto boxAt = [&](double x, double y, ImU32 col) {
      dl->AddRect(v.toScreen({x - 0.5, y + 0.5}), v.toScreen({x + 0.5, y - 0.5}), col, 0, 0, 3.0f);
    };
    const double x = t.points[size_t(n)][0], y = t.points[size_t(n)][1];
    boxAt(x, y, role(Role::CurrentCell));
    for (const auto& w : contextWalls(c)) boxAt(x + w[0], y + w[1], role(Role::NeighbourOccupied));
    ctx_line = "LCNP at step " + std::to_string(n) + ": context " + contextText(c);
  }
  dl->PopClipRect();
  // the legend: two rows under the view
  ImVec2 lp{v.origin.x + 6, v.origin.y + v.size.y + 6};
  auto entry = [&](ImU32 col, const std::string& text) {
    const float w = ImGui::CalcTextSize(text.c_str()).x + 28;
    if (lp.x + w > v.origin.x + v.size.x) lp = {v.origin.x + 6, lp.y + ImGui::GetTextLineHeight() + 6};
    dl->AddRectFilled({lp.x, lp.y + 3}, {lp.x + 14, lp.y + 13}, col);
    dl->AddText({lp.x + 18, lp.y}, IM_COL32(230, 230, 230, 255), text.c_str());
    lp.x += w;
  };
  entry(role(Role::Obstacle), "floor, hole" + std::string(snap->point_scene->step_height > 0 ? ", step" : ""));
  entry(role(Role::Path), "nominal path");
  entry(role(Role::StartGhost, 1.0f), "start disc");
  for (const PointTrace& t : d.traces)
    entry(hexColour(t.colour), t.label + (t.success ? ": in the hole" : ": failed") + " (" + std::to_string(t.steps) + ")");
  if (!ctx_line.empty()) entry(role(Role::CurrentCell), ctx_line);
  ImGui::End();
}

void Studio::pointSceneHeader() {
  auto snap = engine_.snapshot();
  ImGui::Text("point robot: %s", snap->point_scene_name.c_str());
  ImGui::PushTextWrapPos(0);
  ImGui::TextDisabled("Chapter 1 (§1.2): a point robot, 8-neighbour moves, the x position read within ±8 hole widths, "
                      "the local context with its random error, 10%% control error. LCNP's local controllers and the "
                      "plain map follow the nominal path; the behaviours (Figs. 1-8, 1-9) need none.");
  ImGui::PopTextWrapPos();
  const bool running = snap->status == SessionStatus::Running || engine_.session().busy();
  ImGui::SetNextItemWidth(120);
  ImGui::InputInt("seed", &point_seed_);
  point_seed_ = std::max(0, point_seed_);
  ImGui::SetNextItemWidth(120);
  ImGui::InputInt("budget (actions)", &point_budget_);
  point_budget_ = std::clamp(point_budget_, 1, 100000);
  ImGui::BeginDisabled(running);
  if (ImGui::Button(running ? "running…" : "Run the point robot", {-1, 0})) runPointRobot(point_seed_);
  ImGui::EndDisabled();
  ImGui::TextWrapped("status: %s%s%s", statusName(snap->status), snap->message.empty() ? "" : " — ", snap->message.c_str());
  const int steps = pointSteps();
  if (steps > 0) {
    int s = pointScrub();
    ImGui::SetNextItemWidth(-1);
    if (ImGui::SliderInt("##point-scrub", &s, 0, steps, "step %d")) pointScrubTo(s);
  }
  if (snap->point_runs && ImGui::BeginTable("point-figures", 4, ImGuiTableFlags_RowBg)) {
    ImGui::TableSetupColumn("method");
    ImGui::TableSetupColumn("result");
    ImGui::TableSetupColumn("actions");
    ImGui::TableSetupColumn("context errors");
    ImGui::TableHeadersRow();
    for (const auto& [m, r] : *snap->point_runs) {
      ImGui::TableNextRow();
      ImGui::TableSetColumnIndex(0);
      ImGui::TextUnformatted(pointMethodName(m));
      ImGui::TableSetColumnIndex(1);
      ImGui::TextColored(r.success ? ImVec4{0.3f, 0.9f, 0.4f, 1} : ImVec4{1, 0.4f, 0.3f, 1}, "%s", r.success ? "in the hole" : "failed");
      ImGui::TableSetColumnIndex(2);
      ImGui::Text("%d", r.steps);
      ImGui::TableSetColumnIndex(3);
      ImGui::Text("%d", r.context_errors);
    }
    ImGui::EndTable();
  }
  ImGui::End();
}

nlohmann::json Studio::pointGeometry() const {
  nlohmann::json j = {{"active", point_mode_}};
  if (!point_mode_) return j;
  const View2D& v = point_view_;
  j["view"] = {{"visible", point_frame_ == frame_no_}, {"origin", {v.origin.x, v.origin.y}}, {"size", {v.size.x, v.size.y}},
               {"scale", v.scale}, {"centre", {v.centre.x, v.centre.y}}};
  j["drawing"] = toJson(point_drawing_);
  j["scrub"] = pointScrub();
  j["steps"] = pointSteps();
  auto snap = engine_.snapshot();
  j["status"] = statusName(snap->status);
  return j;
}

} // namespace lcnp::ui
