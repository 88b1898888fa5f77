// [SECTION] the car domain (§4.3, docs/car.md): opening car scenes, the car view, the Car panel with
// Plan & track and the tracked run's scrubber. A car scene goes through the Session like a pushing
// scene (EngineAdapter::openCar → Session::loadCarScene); the run is Session::postRunCar.
#include "core/util/error.h"
#include "core/view/triangulate.h"
#include "ui/car_palette.h"
#include "core/view/format.h"
#include "ui/gl.h"
#include "ui/studio.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

namespace lcnp::ui {
namespace {

ImU32 pack(Rgba c, float alpha = 1.0f) { return packRgba(c, alpha); }
ImU32 role(Role r, float alpha = 1.0f) { return packRgba(roleColour(r), alpha); }
ImU32 opaque(Rgba c, float f = 1.0f) { return packRgba({c.r * f, c.g * f, c.b * f, 1.0f}); }

std::vector<ImVec2> screen(const View2D& v, const std::vector<Vec2>& pts) {
  std::vector<ImVec2> out;
  out.reserve(pts.size());
  for (Vec2 p : pts) out.push_back(v.toScreen(p));
  return out;
}

void polyline(ImDrawList* dl, const View2D& v, const std::vector<Vec2>& pts, ImU32 c, float thickness) {
  if (pts.size() < 2) return;
  std::vector<ImVec2> s = screen(v, pts);
  dl->AddPolyline(s.data(), int(s.size()), c, 0, thickness);
}

void outlineLoop(ImDrawList* dl, const View2D& v, const Loop& loop, ImU32 c, float thickness) {
  if (loop.size() < 2) return;
  std::vector<ImVec2> s = screen(v, loop);
  dl->AddPolyline(s.data(), int(s.size()), c, ImDrawFlags_Closed, thickness);
}

void fillPolygon(ImDrawList* dl, const View2D& v, const Polygon& p, ImU32 c) {
  const ImVec2 uv = ImGui::GetFontTexUvWhitePixel();
  std::vector<Triangle2> tris = triangulate(p);
  if (tris.empty()) return;
  dl->PrimReserve(int(tris.size() * 3), int(tris.size() * 3));
  for (const Triangle2& t : tris)
    for (int k = 0; k < 3; ++k) {
      dl->PrimWriteIdx(ImDrawIdx(dl->_VtxCurrentIdx));
      dl->PrimWriteVtx(v.toScreen(t[size_t(k)]), uv, c);
    }
}

// the car body with a mark across its front half, so the heading reads at a glance
void carShape(ImDrawList* dl, const View2D& v, const Polygon& body, const Pose2& q, double front, ImU32 fill, ImU32 line,
              float thickness) {
  if (fill) fillPolygon(dl, v, body, fill);
  outlineLoop(dl, v, body.outer, line, thickness);
  const Vec2 a{q.x, q.y}, f = a + rotate(Vec2{front, 0}, q.theta);
  dl->AddLine(v.toScreen(a), v.toScreen(f), line, thickness);
  dl->AddCircleFilled(v.toScreen(a), std::max(2.0f, thickness + 1), line);
}

void overlay(ImDrawList* dl, ImVec2 at, const char* text) {
  ImVec2 ts = ImGui::CalcTextSize(text);
  dl->AddRectFilled({at.x - 4, at.y - 2}, {at.x + ts.x + 4, at.y + ts.y + 2}, IM_COL32(20, 22, 26, 210), 3);
  dl->AddText(at, IM_COL32(235, 235, 235, 255), text);
}

nlohmann::json poseJson(const Pose2& p) { return {p.x, p.y, radToDeg(p.theta)}; }

} // namespace

// ---------------------------------------------------------------- [SECTION] opening and running

void Studio::leaveEditor() {
  if (replay_) stopReplay();
  selected_.clear();
  polygon_pts_.clear();
  tool_ = Tool::Select;
  drag_ = Drag::None;
}

bool Studio::openCar(const std::string& path, std::string* error) {
  try {
    engine_.openCar(path);  // through the Session: validated there, nothing changes on bad input
    auto snap = engine_.snapshot();
    if (snap->domain != SessionDomain::Car || !snap->car_scene) throw InputError(path, "", "the Session did not take the car scene");
    leaveEditor();
    car_mode_ = true;
    point_mode_ = false;
    car_scene_ = snap->car_scene;
    car_reported_.reset();
    car_waiting_ = false;
    car_scrub_ = -1;
    car_play_ = false;
    car_view_.scale = 0;
    dirty_ = false;
    std::string abs = resolveCarScenePath(path);
    abs = std::filesystem::absolute(abs).string();
    file_ = abs;
    addRecent(settings_, abs);
    settings_.last_scene = abs;
    tab_request_ = int(PanelTab::Car);
    status_ = "opened car scene " + abs + "  (T: plan & track)";
    return true;
  } catch (const std::exception& e) {
    if (error) *error = e.what();
    status_ = std::string("open failed: ") + e.what();
    return false;
  }
}

bool Studio::runCar() {
  if (!car_mode_) {
    status_ = "plan & track is for car scenes: open one from File > Open (Car scenes)";
    return false;
  }
  engine_.runCar();
  car_waiting_ = true;
  car_play_ = false;
  car_scrub_ = -1;  // the new run is shown at its end
  status_ = "planning… (k–δ table, backchaining, tracking under noise)";
  return true;
}

// the status line follows the posted run: planning…, then succeeded / failed with the reason
void Studio::carFollowRun() {
  auto snap = engine_.snapshot();
  if (snap->domain != SessionDomain::Car) return;
  auto r = snap->car_run;
  if (r && r != car_reported_) {
    car_reported_ = r;
    car_waiting_ = false;
    char buf[256];
    if (r->success)
      std::snprintf(buf, sizeof buf, "car: succeeded — %.1f m, %s, planned in %.0f ms, tracked within %.2f m",
                    r->path_length, countText(r->reversals, "reversal").c_str(), r->plan_ms, r->track_error);
    else
      std::snprintf(buf, sizeof buf, "car: failed — %s", r->reason.empty() ? "(no reason given)" : r->reason.c_str());
    status_ = buf;
  } else if (car_waiting_ && snap->status == SessionStatus::Planning) {
    status_ = "planning… (k–δ table, backchaining, tracking under noise)";
  } else if (car_waiting_ && snap->status == SessionStatus::Error) {
    car_waiting_ = false;
    status_ = "car: failed — " + snap->message;
  } else if (car_waiting_ && snap->status == SessionStatus::Idle && snap->message == "cancelled") {
    car_waiting_ = false;
    status_ = "car: cancelled";
  }
  // playing the tracked run: the whole of it in about eight seconds
  if (car_play_ && r && r->track.poses.size() > 1) {
    const double now = ImGui::GetTime();
    const int n = int(r->track.poses.size());
    const double rate = std::max(10.0, n / 8.0);
    if (car_play_at_ <= 0) car_play_at_ = now;
    const int adv = int((now - car_play_at_) * rate);
    if (adv > 0) {
      car_play_at_ += adv / rate;
      const int i = carScrub() + adv;
      if (i >= n - 1) {
        car_scrub_ = -1;
        car_play_ = false;
      } else {
        car_scrub_ = i;
      }
    }
  } else {
    car_play_at_ = 0;
  }
}

void Studio::carScrubTo(int pose) {
  auto r = engine_.carRun();
  const int n = r ? int(r->track.poses.size()) : 0;
  car_scrub_ = n == 0 ? -1 : std::clamp(pose, 0, n - 1);
  if (car_scrub_ == n - 1) car_scrub_ = -1;
}

int Studio::carScrub() const {
  auto r = engine_.carRun();
  const int n = r ? int(r->track.poses.size()) : 0;
  if (n == 0) return -1;
  return car_scrub_ < 0 ? n - 1 : std::min(car_scrub_, n - 1);
}

bool Studio::showCarLayer(const std::string& what, bool on) {
  bool* f = what == "path" ? &car_layers_.path : what == "outlines" ? &car_layers_.outlines
          : what == "track" ? &car_layers_.track : what == "holonomic" ? &car_layers_.holonomic
          : what == "plain" ? &car_layers_.plain : nullptr;
  if (!f) return false;
  *f = on;
  return true;
}

void Studio::carShortcuts() {
  auto pressed = [](int key, bool repeat = false) { return ImGui::IsKeyPressed(key, repeat); };
  if (pressed(GLFW_KEY_T)) runCar();
  if (pressed(GLFW_KEY_SPACE) && engine_.carRun()) {
    if (!car_play_ && car_scrub_ < 0) car_scrub_ = 0;  // from the end: play again from the start
    car_play_ = !car_play_;
  }
  if (pressed(GLFW_KEY_LEFT, true)) carScrubTo(carScrub() - 1);
  if (pressed(GLFW_KEY_RIGHT, true)) carScrubTo(carScrub() + 1);
  if (pressed(GLFW_KEY_HOME)) carScrubTo(0);
  if (pressed(GLFW_KEY_END)) carScrubTo(-1 + (1 << 30));
  if (pressed(GLFW_KEY_ESCAPE)) car_play_ = false;
  if (pressed(GLFW_KEY_L)) settings_.show_legend = !settings_.show_legend;
  if (pressed(GLFW_KEY_F)) fitViews();
  if (pressed(GLFW_KEY_O) || pressed(GLFW_KEY_R) || pressed(GLFW_KEY_P))
    status_ = "car scene: pushing runs and the editor are not applicable (T plans and tracks the car)";
}

// ---------------------------------------------------------------- [SECTION] side panel

void Studio::carSceneHeader() {
  const CarScene& cs = *car_scene_;
  ImGui::Text("car: %s", cs.name.empty() ? "(unnamed)" : cs.name.c_str());
  ImGui::TextDisabled("%s", file_.empty() ? "not saved yet" : std::filesystem::path(file_).filename().c_str());
  if (!cs.description.empty()) {
    ImGui::PushTextWrapPos(0);
    ImGui::TextDisabled("%s", cs.description.c_str());
    ImGui::PopTextWrapPos();
  }
  ImGui::Text("start %.2f %.2f %s", cs.start.x, cs.start.y, degText(radToDeg(cs.start.theta), 0).c_str());
  ImGui::Text("goal  %.2f %.2f %s  (±%.2f m, ±%.0f°)", cs.goal.x, cs.goal.y, degText(radToDeg(cs.goal.theta), 0).c_str(),
              cs.tolerance.position, radToDeg(cs.tolerance.theta));
  if (ImGui::BeginTabBar("car-tabs")) {
    auto tab = [&](const char* label, PanelTab t) {
      const bool want = tab_request_ == int(t);
      if (!ImGui::BeginTabItem(label, nullptr, want ? ImGuiTabItemFlags_SetSelected : 0)) return false;
      if (want) tab_request_ = -1;
      tab_ = t;
      return true;
    };
    if (tab("Car", PanelTab::Car)) {
      carPanel();
      ImGui::EndTabItem();
    }
    if (tab("Parameters", PanelTab::Params)) {
      paramsPanel();
      ImGui::EndTabItem();
    }
    if (tab("Backend", PanelTab::Backend)) {
      ImGui::TextWrapped("car scene: not applicable (the car is simulated by the planner's own model; the World "
                         "backends drive the pushing arm)");
      ImGui::EndTabItem();
    }
    // the pushing tabs asked for by a script or a key land on the Car tab
    if (tab_request_ == int(PanelTab::Scene) || tab_request_ == int(PanelTab::Run)) tab_request_ = int(PanelTab::Car);
    ImGui::EndTabBar();
  }
  ImGui::End();
}

void Studio::carPanel() {
  auto snap = engine_.snapshot();
  auto r = engine_.carRun();
  const bool planning = snap->status == SessionStatus::Planning || (car_waiting_ && engine_.session().busy());
  ImGui::BeginDisabled(planning);
  if (ImGui::Button(planning ? "planning…" : "Plan & track  (T)", {-70, 0})) runCar();
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::BeginDisabled(!planning);
  if (ImGui::Button("Cancel", {-1, 0})) engine_.session().cancel();
  ImGui::EndDisabled();
  if (planning) ImGui::ProgressBar(-1.0f * float(ImGui::GetTime()), {-1, 0}, "planning…");
  ImGui::TextWrapped("status: %s%s%s", statusName(snap->status), snap->message.empty() ? "" : " — ", snap->message.c_str());

  if (ImGui::CollapsingHeader("Last run", ImGuiTreeNodeFlags_DefaultOpen)) {
    if (!r) {
      ImGui::TextDisabled("no run yet: Plan & track (T)");
    } else {
      ImGui::TextColored(r->success ? ImVec4{0.3f, 0.9f, 0.4f, 1} : ImVec4{1, 0.4f, 0.3f, 1}, "%s",
                         r->success ? "succeeded" : "failed");
      if (!r->reason.empty()) {
        ImGui::SameLine();
        ImGui::TextWrapped("%s", r->reason.c_str());
      }
      if (ImGui::BeginTable("car-figures", 2, ImGuiTableFlags_RowBg)) {
        ImGui::TableSetupColumn("figure", ImGuiTableColumnFlags_WidthFixed, ImGui::CalcTextSize("plain controller").x + 6);
        ImGui::TableSetupColumn("value", ImGuiTableColumnFlags_WidthStretch);
        auto row = [](const char* name, const char* fmt, auto... v) {
          ImGui::TableNextRow();
          ImGui::TableSetColumnIndex(0);
          ImGui::TextUnformatted(name);
          ImGui::TableSetColumnIndex(1);
          char buf[160];
          std::snprintf(buf, sizeof buf, fmt, v...);
          ImGui::TextWrapped("%s", buf);
        };
        row("path length", "%.2f m", r->path_length);
        row("reversals", "%d", r->reversals);
        row("plan time", "%.0f ms (table %.0f ms)", r->plan_ms, r->table_ms);
        row("track error", "%.3f m (mean %.3f)", r->track_error, r->track.mean_track_error);
        row("k, δ", "%d, %.2f s", r->k, r->delta_t);
        row("table size", "%zu of %zu (%d/26 cells)", r->table_size, r->raw_sequences, r->coverage);
        row("expansions", "%zu", r->plan.expanded);
        row("start gap", "%.2f m, %.1f°", r->plan.start_gap, radToDeg(r->plan.start_gap_theta));
        row("tracked", "%s, %s, %s, %s", countText(r->track.steps, "step").c_str(), countText(r->track.reversals, "reversal").c_str(),
            countText(r->track.replans, "re-plan").c_str(),
            r->track.success ? "in the goal set" : (r->track.collided ? "collided" : "missed the goal"));
        row("final error", "%.2f m, %.1f°", r->track.final_position_error, radToDeg(r->track.final_theta_error));
        row("holonomic path", "%s, %zu cells", r->holonomic.found ? "found" : "none", r->holonomic.cells.size());
        row("plain controller", "%s, %s, %s", countText(r->plain.steps, "step").c_str(), countText(r->plain.reversals, "reversal").c_str(),
            r->plain.success ? "reached" : "did not reach");
        ImGui::EndTable();
      }
    }
  }

  if (ImGui::CollapsingHeader("Tracked run", ImGuiTreeNodeFlags_DefaultOpen)) {
    const int n = r ? int(r->track.poses.size()) : 0;
    if (n == 0) {
      ImGui::TextDisabled("no tracked run yet");
    } else {
      int i = carScrub();
      ImGui::SetNextItemWidth(-1);
      if (ImGui::SliderInt("##car-scrub", &i, 0, n - 1, "pose %d")) {
        car_play_ = false;
        carScrubTo(i);
      }
      if (ImGui::SmallButton("|<")) carScrubTo(0);
      ImGui::SameLine();
      if (ImGui::SmallButton("<")) carScrubTo(carScrub() - 1);
      ImGui::SameLine();
      if (ImGui::SmallButton(car_play_ ? "pause" : "play")) {
        if (!car_play_ && car_scrub_ < 0) car_scrub_ = 0;
        car_play_ = !car_play_;
      }
      ImGui::SameLine();
      if (ImGui::SmallButton(">")) carScrubTo(carScrub() + 1);
      ImGui::SameLine();
      if (ImGui::SmallButton(">|")) carScrubTo(n - 1);
      const Pose2& q = r->track.poses[size_t(carScrub())];
      ImGui::Text("%d / %d: %.2f %.2f %s", carScrub(), n - 1, q.x, q.y, degDeltaText(radToDeg(q.theta), 0).c_str());
    }
  }

  if (ImGui::CollapsingHeader("Show", ImGuiTreeNodeFlags_DefaultOpen)) {
    ImGui::Checkbox("path", &car_layers_.path);
    ImGui::SameLine();
    ImGui::Checkbox("car outlines", &car_layers_.outlines);
    ImGui::SameLine();
    ImGui::Checkbox("tracked run", &car_layers_.track);
    ImGui::Checkbox("holonomic path", &car_layers_.holonomic);
    ImGui::SameLine();
    ImGui::Checkbox("plain controller", &car_layers_.plain);
  }

  if (ImGui::CollapsingHeader("Car parameters", ImGuiTreeNodeFlags_DefaultOpen)) {
    for (const ParamSpec& p : paramSpecs())
      if (p.group == "car" || p.name == "seed") paramControl(p, snap->params);
    ImGui::TextDisabled("the next Plan & track uses them");
  }
}

// ---------------------------------------------------------------- [SECTION] car view

void Studio::carView() {
  const ImGuiWindowFlags flags = ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse |
                                 ImGuiWindowFlags_NoBackground |
                                 (settings_.layout == Layout::Free ? 0 : ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize |
                                                                             ImGuiWindowFlags_NoCollapse);
  if (!ImGui::Begin("Car scene", nullptr, flags)) {
    ImGui::End();
    return;
  }
  car_frame_ = frame_no_;
  const CarScene& cs = *car_scene_;
  auto run = engine_.carRun();
  if (car_drawing_scene_ != car_scene_.get() || car_drawing_run_ != run.get()) {
    car_drawing_ = drawCarScene(cs, run.get());
    car_drawing_scene_ = car_scene_.get();
    car_drawing_run_ = run.get();
  }
  const CarDrawing& d = car_drawing_;
  ImDrawList* dl = ImGui::GetWindowDrawList();
  View2D& v = car_view_;
  const float lh = ImGui::GetTextLineHeight() + 10;
  v.origin = ImGui::GetCursorScreenPos();
  v.size = ImGui::GetContentRegionAvail();
  v.size.x = std::max(v.size.x, 50.0f);
  v.size.y = std::max(v.size.y - (settings_.show_legend ? lh : 0), 50.0f);
  ImGui::InvisibleButton("car-canvas", v.size,
                         ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight | ImGuiButtonFlags_MouseButtonMiddle);
  const bool hovered = ImGui::IsItemHovered();
  if (v.scale == 0) {
    v.fit(d.workspace);
    v.scale /= 0.9;  // fill the canvas: the workspace border is the picture's frame
    v.scale *= 0.97;
  }
  {  // pan (right / middle drag, or left drag: there is nothing to edit) and wheel zoom about the cursor
    ImGuiIO& io = ImGui::GetIO();
    if (hovered && (ImGui::IsMouseDragging(ImGuiMouseButton_Right, 0) || ImGui::IsMouseDragging(ImGuiMouseButton_Middle, 0) ||
                    ImGui::IsMouseDragging(ImGuiMouseButton_Left, 0))) {
      v.centre.x -= io.MouseDelta.x / v.scale;
      v.centre.y += io.MouseDelta.y / v.scale;
    }
    if (hovered && io.MouseWheel != 0) {
      Vec2 before = v.toWorld(io.MousePos);
      v.scale = std::clamp(v.scale * std::pow(1.15, io.MouseWheel), 2.0, 2000.0);
      v.centre += before - v.toWorld(io.MousePos);
    }
  }
  const float px_per_m = float(v.scale);
  const double front = cs.car.length - cs.car.rear_overhang;  // reference point → front bumper

  dl->PushClipRect(v.origin, {v.origin.x + v.size.x, v.origin.y + v.size.y}, true);
  dl->AddRectFilled(v.origin, {v.origin.x + v.size.x, v.origin.y + v.size.y}, IM_COL32(30, 32, 36, 255));
  const ImVec2 w0 = v.toScreen({d.workspace.xmin, d.workspace.ymax}), w1 = v.toScreen({d.workspace.xmax, d.workspace.ymin});
  dl->AddRectFilled(w0, w1, pack(carpal::kGround));
  // a 1 m grid, faint, for reading distances
  if (px_per_m >= 8)
    for (double x = std::ceil(d.workspace.xmin); x <= d.workspace.xmax; x += 1)
      dl->AddLine(v.toScreen({x, d.workspace.ymin}), v.toScreen({x, d.workspace.ymax}), pack(carpal::kGrid));
  if (px_per_m >= 8)
    for (double y = std::ceil(d.workspace.ymin); y <= d.workspace.ymax; y += 1)
      dl->AddLine(v.toScreen({d.workspace.xmin, y}), v.toScreen({d.workspace.xmax, y}), pack(carpal::kGrid));
  dl->AddRect(w0, w1, role(Role::Workspace), 0, 0, 2.0f);

  for (size_t i = 0; i < d.obstacles.size(); ++i) {
    fillPolygon(dl, v, d.obstacles[i], role(Role::Obstacle));
    outlineLoop(dl, v, d.obstacles[i].outer, opaque(roleColour(Role::Obstacle), 0.6f), 1.5f);
    const Box2 b = bounds(d.obstacles[i]);
    const char* label = d.obstacle_ids[i].c_str();
    const ImVec2 ts = ImGui::CalcTextSize(label);
    if ((b.xmax - b.xmin) * v.scale > ts.x + 6 && (b.ymax - b.ymin) * v.scale > ts.y + 2) {
      const ImVec2 c = v.toScreen(areaCentroid(d.obstacles[i]));
      dl->AddText({c.x - ts.x / 2, c.y - ts.y / 2}, IM_COL32(255, 255, 255, 200), label);
    }
  }

  // the goal set: a ring of the position tolerance and the heading tolerance as a wedge
  {
    const ImVec2 g = v.toScreen({d.goal.x, d.goal.y});
    const float rad = float(d.tolerance.position * v.scale);
    dl->AddCircleFilled(g, rad, pack(carpal::kTolerance, 0.18f), 48);
    dl->AddCircle(g, rad, pack(carpal::kTolerance), 48, 1.5f);
    const double len = std::max(d.tolerance.position * 2.5, 1.2);
    for (double s : {-1.0, 1.0}) {
      const Vec2 e = Vec2{d.goal.x, d.goal.y} + rotate(Vec2{len, 0}, d.goal.theta + s * d.tolerance.theta);
      dl->AddLine(g, v.toScreen(e), pack(carpal::kTolerance), 1.2f);
    }
  }
  // the start and the goal cars
  carShape(dl, v, d.goal_body, d.goal, front, role(Role::GoalGhost),
           opaque(roleColour(Role::GoalGhost), 1.0f), 2.0f);
  carShape(dl, v, d.start_body, d.start, front, role(Role::StartGhost),
           opaque(roleColour(Role::StartGhost), 1.0f), 2.0f);

  if (run) {
    if (car_layers_.plain) polyline(dl, v, d.plain, pack(carpal::kPlain), 1.2f);
    if (car_layers_.holonomic) {
      polyline(dl, v, d.holonomic, pack(carpal::kHolonomic), 1.5f);
      if (d.holonomic.size() <= 60)  // vertices only where they are few enough to read
        for (Vec2 p : d.holonomic) dl->AddCircleFilled(v.toScreen(p), 2.5f, pack(carpal::kHolonomic));
    }
    if (car_layers_.path && car_layers_.outlines)
      for (const CarOutline& o : d.outlines)
        outlineLoop(dl, v, o.body.outer, pack(o.forward ? carpal::kForward : carpal::kBackward, 0.55f), 1.2f);
    if (car_layers_.path) {
      for (const CarStretch& s : d.path) polyline(dl, v, s.points, pack(s.forward ? carpal::kForward : carpal::kBackward), 4.0f);
      for (Vec2 k : d.knots) dl->AddCircleFilled(v.toScreen(k), 2.0f, IM_COL32(235, 235, 235, 200));
    }
    // the tracked run, thin over the path it follows, and the car on it at the scrubber's pose
    if (car_layers_.track)
      for (const std::vector<Vec2>& p : d.replanned) polyline(dl, v, p, pack(carpal::kReplanned), 4.0f);
    if (car_layers_.track) polyline(dl, v, d.track, pack(carpal::kTrack), 1.5f);
    if (car_layers_.track && !run->track.poses.empty()) {
      const Pose2& q = run->track.poses[size_t(carScrub())];
      carShape(dl, v, carBodyAt(carPolygon(cs.car), q), q, front, pack(carpal::kTrackedCar), opaque(carpal::kTrack), 2.5f);
    }
    if (car_layers_.path)  // the reversals on top of everything: few, and the point of the picture
      for (Vec2 p : d.reversals) {
        const ImVec2 s = v.toScreen(p);
        dl->AddCircleFilled(s, 6.0f, pack(carpal::kReversal));
        dl->AddCircle(s, 6.0f, IM_COL32(255, 255, 255, 255), 0, 1.5f);
      }
  }

  // labels and the scale bar
  auto label = [&](const Pose2& q, const char* text) {
    const ImVec2 ts = ImGui::CalcTextSize(text);
    const Box2 b = bounds(carBodyAt(carPolygon(cs.car), q));
    const ImVec2 p = v.toScreen({(b.xmin + b.xmax) / 2, b.ymax});
    dl->AddText({p.x - ts.x / 2, p.y - ts.y - 2}, IM_COL32(240, 240, 240, 255), text);
  };
  label(d.start, "start");
  label(d.goal, "goal");
  {
    const double metres = v.scale > 60 ? 1 : v.scale > 15 ? 5 : 10;
    const ImVec2 o{v.origin.x + 14, v.origin.y + v.size.y - 16};
    dl->AddLine(o, {o.x + float(metres * v.scale), o.y}, IM_COL32(240, 240, 240, 255), 3.0f);
    char t[16];
    std::snprintf(t, sizeof t, "%.0f m", metres);
    dl->AddText({o.x, o.y - 18}, IM_COL32(240, 240, 240, 255), t);
  }
  char info[200];
  std::snprintf(info, sizeof info, "car scene %s  %.0f × %.0f m%s", cs.name.c_str(), d.workspace.xmax - d.workspace.xmin,
                d.workspace.ymax - d.workspace.ymin, run ? "" : "   [T: plan & track]");
  overlay(dl, {v.origin.x + v.size.x - ImGui::CalcTextSize(info).x - 12, v.origin.y + 8}, info);
  if (run) {
    char fig[200];
    if (run->success || run->plan.found)
      std::snprintf(fig, sizeof fig, "%s: %.1f m, %s, %.0f ms, track error %.2f m   pose %d / %zu",
                    run->success ? "succeeded" : "failed", run->path_length, countText(run->reversals, "reversal").c_str(), run->plan_ms, run->track_error,
                    std::max(0, carScrub()), run->track.poses.empty() ? 0 : run->track.poses.size() - 1);
    else
      std::snprintf(fig, sizeof fig, "failed: %s", run->reason.c_str());
    overlay(dl, {v.origin.x + 10, v.origin.y + 8}, fig);
  }
  if (hovered) {
    const Vec2 m = v.toWorld(ImGui::GetIO().MousePos);
    char pos[64];
    std::snprintf(pos, sizeof pos, "%.2f, %.2f m", m.x, m.y);
    overlay(dl, {v.origin.x + v.size.x - ImGui::CalcTextSize(pos).x - 12, v.origin.y + v.size.y - 24}, pos);
  }
  dl->PopClipRect();

  if (settings_.show_legend) {  // one row of swatches under the view
    const ImVec2 at{v.origin.x, v.origin.y + v.size.y};
    dl->AddRectFilled(at, {at.x + v.size.x, at.y + lh}, IM_COL32(24, 26, 30, 255));
    struct Item { const char* name; Rgba c; };
    const Item items[] = {{"obstacle", roleColour(Role::Obstacle)}, {"start", roleColour(Role::StartGhost)},
                          {"goal", roleColour(Role::GoalGhost)},    {"forwards", carpal::kForward},
                          {"backwards", carpal::kBackward},         {"reversal", carpal::kReversal},
                          {"tracked run", carpal::kTrack},          {"re-planned", carpal::kReplanned},
                          {"holonomic path", carpal::kHolonomic},
                          {"plain controller", carpal::kPlain}};
    float x = at.x + 8;
    for (const Item& it : items) {
      const float tw = ImGui::CalcTextSize(it.name).x;
      if (x + tw + 22 > at.x + v.size.x) break;
      Rgba c = it.c;
      c.a = std::max(c.a, 0.6f);
      dl->AddRectFilled({x, at.y + 7}, {x + 12, at.y + lh - 7}, packRgba(c));
      dl->AddText({x + 16, at.y + 5}, IM_COL32(225, 225, 225, 255), it.name);
      x += tw + 30;
    }
  }
  ImGui::End();
}

// ---------------------------------------------------------------- [SECTION] geometry for tests

nlohmann::json Studio::carGeometry() const {
  nlohmann::json j = {{"active", car_mode_}};
  if (!car_mode_ || !car_scene_) return j;
  const View2D& v = car_view_;
  j["view"] = {{"visible", car_frame_ == frame_no_}, {"origin", {v.origin.x, v.origin.y}}, {"size", {v.size.x, v.size.y}},
               {"scale", v.scale}, {"centre", {v.centre.x, v.centre.y}}};
  j["scene"] = carSceneToJson(*car_scene_);
  j["layers"] = {{"path", car_layers_.path}, {"outlines", car_layers_.outlines}, {"track", car_layers_.track},
                 {"holonomic", car_layers_.holonomic}, {"plain", car_layers_.plain}};
  j["playing"] = car_play_;
  j["busy"] = engine_.snapshot()->status == SessionStatus::Planning;
  if (auto r = engine_.carRun()) {
    j["run"] = carRunToJson(*r, true);
    j["scrub"] = carScrub();
    if (!r->track.poses.empty()) j["shown_pose"] = poseJson(r->track.poses[size_t(carScrub())]);
    const CarDrawing d = drawCarScene(*car_scene_, r.get());
    nlohmann::json st = nlohmann::json::array();
    for (const CarStretch& s : d.path) {
      nlohmann::json pts = nlohmann::json::array();
      for (Vec2 p : s.points) pts.push_back({p.x, p.y});
      st.push_back({{"forward", s.forward}, {"points", pts}});
    }
    j["stretches"] = st;
    nlohmann::json rv = nlohmann::json::array();
    for (Vec2 p : d.reversals) rv.push_back({p.x, p.y});
    j["reversal_points"] = rv;
    j["outlines"] = d.outlines.size();
  }
  return j;
}

} // namespace lcnp::ui
