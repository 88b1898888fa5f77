// [SECTION] polygon tool · run logs and replay · metrics · parameters · backend · arm panel · camera panel
#include "ui/studio.h"
#include "core/view/format.h"


#include "core/robot/rig_protocol.h"
#include "core/util/error.h"
#include "ui/gl.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

namespace lcnp::ui {

namespace {
// "12 ms ago", or "none yet" before the first one (the rig client's 1e9 ms sentinel)
std::string heartbeatText(double ms) {
  const std::string t = agoText(ms);
  return t == "none yet" ? t : t + " ago";
}

double nowSeconds() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

const ImVec4 kError{1, 0.4f, 0.3f, 1};
const ImU32 kArmLink = IM_COL32(255, 150, 40, 255);    // the Puma's links
const ImU32 kArmJoint = IM_COL32(250, 250, 250, 255);
const ImU32 kArmWaypoint = IM_COL32(60, 200, 255, 255);
const ImU32 kDetection = IM_COL32(40, 230, 90, 255);   // a recognized outline
const ImU32 kAmbiguous = IM_COL32(255, 60, 220, 255);  // an ambiguous one
const ImU32 kCalibration = IM_COL32(255, 220, 40, 255);

bool isNumberArray(const nlohmann::json& j, size_t n) {
  if (!j.is_array() || j.size() < n) return false;
  for (size_t i = 0; i < n; ++i)
    if (!j[i].is_number()) return false;
  return true;
}

/// [[x, y, z], …] → points (malformed entries skipped)
std::vector<std::array<double, 3>> points3(const nlohmann::json& j) {
  std::vector<std::array<double, 3>> out;
  if (!j.is_array()) return out;
  for (const auto& p : j)
    if (isNumberArray(p, 3)) out.push_back({p[0].get<double>(), p[1].get<double>(), p[2].get<double>()});
  return out;
}

template <class T> T get(const nlohmann::json& j, const char* key, T fallback) {
  if (!j.is_object() || !j.contains(key)) return fallback;
  try {
    return j[key].get<T>();
  } catch (const std::exception&) {
    return fallback;
  }
}

} // namespace

// ---------------------------------------------------------------- [SECTION] polygon tool

void Studio::setTool(Tool t) {
  if (t != Tool::Polygon) polygon_pts_.clear();
  tool_ = t;
  if (t == Tool::Polygon) status_ = "polygon: click the vertices on the table; Enter or the first vertex closes it";
}

void Studio::addPolygonVertex(Vec2 p) {
  if (!polygon_pts_.empty() && norm(p - polygon_pts_.back()) < 1e-4) return;  // a double click
  if (nextEdgeCrosses(polygon_pts_, p)) {
    status_ = "polygon: that edge would cross the outline (Backspace drops the last vertex)";
    return;
  }
  polygon_pts_.push_back(p);
}

bool Studio::closePolygon() {
  Loop outline = polygon_pts_;
  if (auto why = checkDrawnPolygon(outline, scene().workspace)) {
    status_ = "polygon refused: " + *why;
    return false;
  }
  const Obstacle o = polygonObstacle(scene(), outline);
  if (!addObstacle(o)) return false;
  polygon_pts_.clear();
  status_ = "added " + o.id + " (" + std::to_string(outline.size()) + " vertices)";
  return true;
}

void Studio::cancelPolygon() {
  polygon_pts_.clear();
  status_ = "polygon cancelled";
}

// ---------------------------------------------------------------- [SECTION] run logs and replay

bool Studio::loadRunLog(const std::string& path, std::string* error) {
  try {
    if (car_mode_ || point_mode_)
      throw InputError(path, "", std::string("a run log replays a pushing run: open its pushing scene first (this is a ") +
                                     (car_mode_ ? "car scene)" : "point robot's scene)"));
    std::vector<LogRecord> log = readRunLog(path);
    if (log.empty()) throw InputError(path, "", "the run log has no records");
    startReplay(std::move(log), std::filesystem::absolute(path).string());
    return true;
  } catch (const std::exception& e) {
    if (error) *error = e.what();
    status_ = std::string("run log not opened: ") + e.what();
    return false;
  }
}

bool Studio::saveRunLog(const std::string& path, std::string* error) {
  try {
    if (path.empty()) throw InputError("", "", "no file name");
    std::vector<LogRecord> log = engine_.session().runLogSoFar();
    if (log.empty()) throw InputError(path, "", "there is no run to save (step or run first)");
    writeRunLog(path, log);  // atomic
    status_ = "saved the run log (" + std::to_string(log.size()) + " records) to " + path;
    return true;
  } catch (const std::exception& e) {
    if (error) *error = e.what();
    status_ = std::string("run log not saved: ") + e.what();
    return false;
  }
}

void Studio::startReplay(std::vector<LogRecord> log, const std::string& source) {
  replay_log_ = std::move(log);
  replay_source_ = source;
  replay_ = !replay_log_.empty();
  replay_index_ = 0;
  metrics_version_ = ~0ull;
  status_ = "REPLAY of " + source + ": " + std::to_string(replay_log_.size()) + " records";
}

bool Studio::replayCurrentRun() {
  std::vector<LogRecord> log = engine_.session().runLogSoFar();
  if (log.empty()) {
    status_ = "no run to replay";
    return false;
  }
  const int last = int(log.size()) - 1;
  startReplay(std::move(log), "this run");
  replay_index_ = last;
  return true;
}

void Studio::stopReplay() {
  replay_ = false;
  metrics_version_ = ~0ull;
  status_ = "live";
}

void Studio::scrubTo(int record) {
  if (!replay_) return;
  replay_index_ = std::clamp(record, 0, int(replay_log_.size()) - 1);
}

RunFrame Studio::shownRun() const {
  if (replay_) return replayFrame(replay_log_, replay_index_);
  return liveFrame(*engine_.snapshot());
}

void Studio::runLogShortcuts() {
  auto pressed = [](int key) { return ImGui::IsKeyPressed(key, true); };  // held keys repeat
  if (pressed(GLFW_KEY_LEFT)) scrubTo(replay_index_ - 1);
  if (pressed(GLFW_KEY_RIGHT)) scrubTo(replay_index_ + 1);
  if (pressed(GLFW_KEY_HOME)) scrubTo(0);
  if (pressed(GLFW_KEY_END)) scrubTo(int(replay_log_.size()) - 1);
}

void Studio::replayPanel() {
  const bool has_run = engine_.snapshot()->has_run;
  if (ImGui::Button("Open log...")) {
    open_log_modal_ = true;
    std::snprintf(path_buf_, sizeof path_buf_, "%s", replay_source_ == "this run" ? "" : replay_source_.c_str());
  }
  ImGui::SameLine();
  ImGui::BeginDisabled(!has_run);
  if (ImGui::Button("Save log...")) {
    save_log_modal_ = true;
    std::snprintf(path_buf_, sizeof path_buf_, "run.jsonl");
  }
  ImGui::SameLine();
  if (ImGui::Button("Replay this run")) replayCurrentRun();
  ImGui::EndDisabled();
  // an edit drops the run: its log is kept here so it can still be replayed
  if (!last_run_log_.empty() && ImGui::Button(("Replay the run before the edit (" + std::to_string(last_run_log_.size()) +
                                               " records)").c_str(), {-1, 0}))
    startReplay(last_run_log_, "the run before the edit");
  if (!replay_) {
    ImGui::TextDisabled("live run; open or drop a .jsonl to replay it");
    return;
  }
  ImGui::PushStyleColor(ImGuiCol_Text, ImVec4{1, 0.6f, 0.1f, 1});
  ImGui::TextWrapped("REPLAY: %s", replay_source_.c_str());
  ImGui::PopStyleColor();
  const int n = int(replay_log_.size());
  if (ImGui::ArrowButton("##back", ImGuiDir_Left)) scrubTo(replay_index_ - 1);
  ImGui::SameLine();
  int idx = replay_index_ + 1;
  ImGui::SetNextItemWidth(-70);
  if (ImGui::SliderInt("##record", &idx, 1, n, "record %d")) scrubTo(idx - 1);
  ImGui::SameLine();
  if (ImGui::ArrowButton("##fwd", ImGuiDir_Right)) scrubTo(replay_index_ + 1);
  ImGui::SameLine();
  ImGui::Text("/%d", n);
  const LogRecord& r = replay_log_[size_t(replay_index_)];
  ImGui::Text("cycle %d, t %.2f s, plan %d, segment %d", r.cycle, r.t, r.plan, r.segment);
  ImGui::Text("context %d, controller %d, outcome %s", r.context, r.controller, r.outcome.c_str());
  if (!r.note.empty()) ImGui::TextWrapped("note: %s", r.note.c_str());
  if (ImGui::Button("Back to live", {-1, 0})) stopReplay();
  ImGui::TextDisabled("← / → step, Home / End, Esc back to live");
}

// ---------------------------------------------------------------- [SECTION] metrics

namespace {
// round tick values over [0, hi] (about n of them)
std::vector<float> niceTicks(float hi, int n) {
  if (!(hi > 0)) hi = 1;
  const float raw = hi / float(n), mag = std::pow(10.0f, std::floor(std::log10(raw)));
  float step = 10 * mag;
  for (float f : {1.0f, 2.0f, 5.0f, 10.0f})
    if (f * mag >= raw) { step = f * mag; break; }
  std::vector<float> t{0};
  while (t.back() < hi * 0.9999f) t.push_back(t.back() + step);  // the last tick covers hi
  return t;
}
std::string tickText(float v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", double(std::round(v * 1000) / 1000));
  return b;
}
} // namespace

// One plot of run series against the log record: the y axis with ticks and labels in `unit`, the x
// axis (record) with ticks and labels, a legend line naming each series with its value now.
void Studio::drawPlot(const std::vector<PlotSeries>& series, const char* unit, float height, int at, nlohmann::json& plots) {
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const float lh = ImGui::GetTextLineHeight();
  const float W = std::max(160.0f, ImGui::GetContentRegionAvail().x), H = height;
  const ImVec2 o = ImGui::GetCursorScreenPos();
  ImGui::Dummy({W, H});
  float hi = 1e-3f;
  int n = 0;
  for (const PlotSeries& s : series) {
    n = std::max(n, int(s.values->size()));
    for (float v : *s.values) hi = std::max(hi, v);
  }
  const std::vector<float> yt = niceTicks(hi, 3);
  const std::vector<float> xt = niceTicks(float(std::max(1, n - 1)), 5);
  const float ymax = yt.back(), xmax = xt.back();
  float yw = 0;
  for (float t : yt) yw = std::max(yw, ImGui::CalcTextSize(tickText(t).c_str()).x);
  const ImVec2 p0{o.x + yw + 10, o.y + lh + 4}, p1{o.x + W - 8, o.y + H - lh - 4};  // the plot area
  const ImU32 axis = IM_COL32(200, 200, 200, 255), grid = IM_COL32(255, 255, 255, 28);
  dl->AddRectFilled(p0, p1, IM_COL32(20, 22, 26, 255));
  auto px = [&](float x) { return p0.x + (p1.x - p0.x) * x / xmax; };
  auto py = [&](float y) { return p1.y - (p1.y - p0.y) * y / ymax; };
  for (float t : yt) {
    dl->AddLine({p0.x, py(t)}, {p1.x, py(t)}, grid);
    dl->AddLine({p0.x - 4, py(t)}, {p0.x, py(t)}, axis);
    const std::string s = tickText(t);
    dl->AddText({p0.x - 6 - ImGui::CalcTextSize(s.c_str()).x, py(t) - lh / 2}, axis, s.c_str());
  }
  for (float t : xt) {
    dl->AddLine({px(t), p1.y}, {px(t), p1.y + 3}, axis);
    const std::string s = tickText(t + 1);  // records count from 1
    dl->AddText({std::min(px(t) - ImGui::CalcTextSize(s.c_str()).x / 2, p1.x - ImGui::CalcTextSize(s.c_str()).x), p1.y + 3}, axis, s.c_str());
  }
  dl->AddLine(p0, {p0.x, p1.y}, axis);
  dl->AddLine({p0.x, p1.y}, p1, axis);
  // the legend line: a swatch, the series (unit) and its value at the shown record
  float lx = o.x + 2;
  nlohmann::json names = nlohmann::json::array();
  bool fits = true;
  for (const PlotSeries& s : series) {
    std::vector<ImVec2> pts;
    for (size_t i = 0; i < s.values->size(); ++i) pts.push_back({px(float(i)), py((*s.values)[i])});
    dl->PushClipRect(p0, p1, true);
    if (pts.size() > 1) dl->AddPolyline(pts.data(), int(pts.size()), s.colour, 0, 2.0f);
    dl->PopClipRect();
    char head[96];
    const float now = s.values->empty() ? 0 : (*s.values)[size_t(std::clamp(at, 0, int(s.values->size()) - 1))];
    std::snprintf(head, sizeof head, "%s%s%s%s %.0f", s.label, *unit ? " (" : "", unit, *unit ? ")" : "", double(now));
    dl->AddLine({lx, o.y + lh / 2}, {lx + 14, o.y + lh / 2}, s.colour, 3.0f);
    dl->AddText({lx + 18, o.y}, IM_COL32(230, 230, 230, 255), head);
    lx += 18 + ImGui::CalcTextSize(head).x + 12;
    fits = fits && lx - 12 <= o.x + W;
    names.push_back(head);
  }
  if (replay_ && n > 1)  // where the scrubbed record is on the curves
    dl->AddLine({px(float(at)), p0.y}, {px(float(at)), p1.y}, IM_COL32(255, 150, 30, 255), 1.5f);
  plots.push_back({{"rect", {o.x, o.y, o.x + W, o.y + H}}, {"area", {p0.x, p0.y, p1.x, p1.y}}, {"legend", names},
                   {"unit", unit}, {"yticks", yt}, {"xticks", xt.size()}, {"legend_fits", fits}});
}

void Studio::metricsPanel() {
  auto snap = engine_.snapshot();
  const std::vector<LogRecord>* log = &replay_log_;
  if (!replay_) {
    if (metrics_version_ != snap->version) {
      live_log_ = engine_.session().runLogSoFar();  // copied once per snapshot, not per frame
      metrics_version_ = snap->version;
    }
    log = &live_log_;
  }
  if (log->empty()) {
    ImGui::TextDisabled("no run yet: the plots fill as the run goes");
    return;
  }
  const Pose2 goal = snap->task.goal;
  RunSeries s = runSeries(*log, goal, snap->path.get(), snap->d_max);
  const int n = int(s.pushes.size());
  const int at = replay_ ? replay_index_ : n - 1;
  nlohmann::json plots = nlohmann::json::array();
  drawPlot({{"to goal", &s.goal_mm, IM_COL32(110, 190, 255, 255)},
            {s.deviation_from_path ? "off path" : "to target", &s.deviation_mm, IM_COL32(255, 170, 60, 255)}},
           "mm", 110, at, plots);
  drawPlot({{"pushes", &s.pushes, IM_COL32(150, 230, 130, 255)}}, "", 72, at, plots);
  ImGui::TextDisabled("x axis: log record; %s", s.deviation_from_path ? "off path: normalized x, y, d_max·θ" : "no path: distance to the record's target");
  ImGui::TextDisabled("%d records%s", n, replay_ ? " (replayed log)" : "");
  metrics_geom_ = {{"records", n}, {"pushes_total", int(s.pushes.back())}, {"shown", at}, {"plots", plots},
                   {"deviation_from_path", s.deviation_from_path}};
  metrics_frame_ = frame_no_;
}

// ---------------------------------------------------------------- [SECTION] parameters

bool Studio::applyParam(const std::string& name, const nlohmann::json& value) {
  try {
    Params p = engine_.session().params();
    p.set(name, value);  // the Session's own checks: unknown name, wrong kind, out of range
  } catch (const std::exception& e) {
    param_errors_[name] = e.what();
    status_ = std::string("parameter refused: ") + e.what();
    return false;
  }
  param_errors_.erase(name);
  // posted, so a running job never blocks the UI; the next snapshot carries the value
  engine_.session().post({{"cmd", "set_param"}, {"name", name}, {"value", value}});
  status_ = "set " + name + " = " + value.dump();
  return true;
}

bool Studio::applyProfile(const std::string& name) {
  if (!findProfile(name)) {
    status_ = "unknown profile '" + name + "' (profiles: " + profileNames() + ")";
    return false;
  }
  engine_.session().post({{"cmd", "profile"}, {"name", name}});  // posted: a running job never blocks the UI
  status_ = "profile " + name;
  return true;
}

void Studio::paramsPanel() {
  auto snap = engine_.snapshot();
  const nlohmann::json& values = snap->params;
  std::vector<std::string> groups;
  for (const ParamSpec& p : paramSpecs())
    if (std::find(groups.begin(), groups.end(), p.group) == groups.end()) groups.push_back(p.group);
  // The profile the values start from (core/session/profiles.h), and what is set on top of it.
  ImGui::SetNextItemWidth(140.0f);
  if (ImGui::BeginCombo("Profile", snap->profile.c_str())) {
    for (const Profile& pr : profiles()) {
      if (ImGui::Selectable(pr.name.c_str(), pr.name == snap->profile)) applyProfile(pr.name);
      if (ImGui::IsItemHovered()) {
        ImGui::BeginTooltip();
        ImGui::PushTextWrapPos(420);
        ImGui::TextUnformatted(pr.help.c_str());
        ImGui::PopTextWrapPos();
        ImGui::EndTooltip();
      }
    }
    ImGui::EndCombo();
  }
  if (!snap->profile_changes.empty()) {
    ImGui::SameLine();
    ImGui::TextDisabled("+ %zu changed", snap->profile_changes.size());
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", snap->profile_changes.dump(1).c_str());
  }
  ImGui::TextDisabled("Enter applies a typed value; hover for help");
  if (car_mode_) {  // a car scene: its group first and open, the pushing groups closed (own ids)
    auto car = std::find(groups.begin(), groups.end(), "car");
    if (car != groups.end()) std::rotate(groups.begin(), car, car + 1);
  }
  for (const std::string& g : groups) {
    const bool open = !car_mode_ || g == "car";
    const std::string label = g + (car_mode_ ? "##car-domain" : "");
    if (!ImGui::CollapsingHeader(label.c_str(), open ? ImGuiTreeNodeFlags_DefaultOpen : 0)) continue;
    for (const ParamSpec& p : paramSpecs())
      if (p.group == g) paramControl(p, values);
  }
}

// one parameter's control (shared by the Parameters tab and the Car panel)
void Studio::paramControl(const ParamSpec& p, const nlohmann::json& values) {
  ImGui::PushID(p.name.c_str());
  const nlohmann::json v = values.contains(p.name) ? values[p.name] : p.def;
  std::string label = p.label + (p.unit.empty() ? "" : " [" + p.unit + "]");
  ImGui::SetNextItemWidth(p.kind == ParamKind::Int ? 100.0f : 80.0f);
  switch (p.kind) {
    case ParamKind::Int: {
      int x = v.is_number() ? v.get<int>() : 0;
      if (ImGui::InputInt(label.c_str(), &x, 1, 10, ImGuiInputTextFlags_EnterReturnsTrue)) applyParam(p.name, x);
      break;
    }
    case ParamKind::Double: {
      double x = v.is_number() ? v.get<double>() : 0.0;
      if (ImGui::InputDouble(label.c_str(), &x, 0, 0, "%.5g", ImGuiInputTextFlags_EnterReturnsTrue)) applyParam(p.name, x);
      break;
    }
    case ParamKind::Bool: {
      bool x = v.is_boolean() && v.get<bool>();
      if (ImGui::Checkbox(label.c_str(), &x)) applyParam(p.name, x);
      break;
    }
    case ParamKind::Choice: {
      const std::string cur = v.is_string() ? v.get<std::string>() : "";
      if (ImGui::BeginCombo(label.c_str(), cur.c_str())) {
        for (const std::string& c : p.choices)
          if (ImGui::Selectable(c.c_str(), c == cur)) applyParam(p.name, c);
        ImGui::EndCombo();
      }
      break;
    }
  }
  if (ImGui::IsItemHovered()) {
    ImGui::BeginTooltip();
    ImGui::Text("%s (%s)", p.name.c_str(), paramKindName(p.kind));
    ImGui::PushTextWrapPos(360);
    ImGui::TextUnformatted(p.help.c_str());
    ImGui::PopTextWrapPos();
    if (p.kind == ParamKind::Int || p.kind == ParamKind::Double)
      ImGui::TextDisabled("range %g … %g%s%s, default %s", p.min, p.max, p.unit.empty() ? "" : " ", p.unit.c_str(),
                          p.def.dump().c_str());
    ImGui::EndTooltip();
  }
  if (auto it = param_errors_.find(p.name); it != param_errors_.end()) {
    ImGui::PushStyleColor(ImGuiCol_Text, kError);
    ImGui::TextWrapped("%s", it->second.c_str());
    ImGui::PopStyleColor();
  }
  ImGui::PopID();
}

// ---------------------------------------------------------------- [SECTION] backend

bool Studio::applyBackend(const std::string& name, const std::string& address) {
  backend_choice_ = name;
  std::snprintf(address_buf_, sizeof address_buf_, "%s", address.c_str());
  backend_error_.clear();
  const std::vector<std::string> known = Session::backends();
  if (std::find(known.begin(), known.end(), name) == known.end()) {
    std::string names;
    for (const std::string& k : known) names += (names.empty() ? "" : ", ") + k;
    backend_error_ = "backend '" + name + "' is not available in this build (backends: " + names + ")";
    status_ = backend_error_;
    return false;
  }
  nlohmann::json options = nlohmann::json::object();
  if (name != "sim") {
    const size_t colon = address.rfind(':');
    const bool port_ok = colon != std::string::npos && colon > 0 && colon + 1 < address.size() &&
                         address.find_first_not_of("0123456789", colon + 1) == std::string::npos;
    if (!port_ok) {
      backend_error_ = "the address is HOST:PORT, e.g. " + rigDefaultAddress() + " (got \"" + address + "\")";
      status_ = backend_error_;
      return false;
    }
    options["address"] = address;
  }
  engine_.pause();
  engine_.session().post({{"cmd", "set_backend"}, {"name", name}, {"options", options}});
  status_ = "backend: " + name + (options.contains("address") ? " at " + address : "");
  return true;
}

void Studio::emergencyStop() {
  engine_.pause();
  engine_.session().emergencyStop();  // never waits for the running job
  ++estops_;
  status_ = "EMERGENCY STOP sent";
}

void Studio::titleBar() {
  auto snap = engine_.snapshot();
  const std::string& name = point_mode_ ? snap->point_scene_name : car_mode_ && car_scene_ ? car_scene_->name : scene().name;
  std::string t = "LCNP Studio — " + (point_mode_ ? std::string("point robot: ") : car_mode_ ? std::string("car: ") : std::string()) +
                  (name.empty() ? std::string("(unnamed)") : name) + (dirty_ ? " *" : "") +
                  " — " + (snap->backend == "sim" ? std::string("Sim") : snap->backend == "rig" ? std::string("Rig (hardware)") : snap->backend) +
                  (replay_ ? " — REPLAY" : "");
  if (t != title_shown_) {
    glfwSetWindowTitle(window_, t.c_str());
    title_shown_ = t;
  }
}

void Studio::backendPanel() {
  auto snap = engine_.snapshot();
  const bool sim = snap->backend == "sim";
  ImGui::Text("active backend:");
  ImGui::SameLine();
  ImGui::TextColored(sim ? ImVec4{0.6f, 0.8f, 1, 1} : ImVec4{1, 0.7f, 0.2f, 1}, "%s", sim ? "Sim (simulator)" : snap->backend.c_str());
  std::vector<std::string> names = Session::backends();
  if (std::find(names.begin(), names.end(), "rig") == names.end()) names.push_back("rig");
  ImGui::SetNextItemWidth(-1);
  if (ImGui::BeginCombo("##backend", backend_choice_.c_str())) {
    for (const std::string& n : names)
      if (ImGui::Selectable(n == "rig" ? "rig (hardware: camera + Puma)" : n == "sim" ? "sim (simulator)" : n.c_str(),
                            n == backend_choice_))
        backend_choice_ = n;
    ImGui::EndCombo();
  }
  if (backend_choice_ != "sim") {
    ImGui::TextUnformatted("rig address (HOST:PORT)");  // above the field: the whole width for the address
    ImGui::SetNextItemWidth(-1);
    ImGui::InputText("##address", address_buf_, sizeof address_buf_);
  }
  if (ImGui::Button("Use this backend", {-1, 0})) applyBackend(backend_choice_, address_buf_);
  ImGui::PushTextWrapPos(0.0f);  // long errors and hints wrap at the panel's edge instead of being cut
  if (!backend_error_.empty()) ImGui::TextColored(kError, "%s", backend_error_.c_str());
  if (snap->status == SessionStatus::Error || snap->status == SessionStatus::Failed || snap->message.find("world fault") != std::string::npos)
    if (!snap->message.empty()) {
      ImGui::PushStyleColor(ImGuiCol_Text, kError);
      ImGui::TextWrapped("%s", snap->message.c_str());
      ImGui::PopStyleColor();
    }
  ImGui::Separator();
  nlohmann::json st = armStatus();
  if (sim && !arm_override_) {
    ImGui::TextDisabled("simulation: no arm, no link");
  } else {
    const std::string link = get<std::string>(st, "link", "?");
    ImGui::Text("link %s, heartbeat %s%s", link.c_str(), heartbeatText(get<double>(st, "heartbeat_age_ms", -1)).c_str(),
                get<bool>(st, "estop", false) ? ", E-STOPPED" : "");
  }
  ImGui::PushStyleColor(ImGuiCol_Button, ImVec4{0.75f, 0.08f, 0.08f, 1});
  ImGui::PushStyleColor(ImGuiCol_ButtonHovered, ImVec4{0.9f, 0.15f, 0.1f, 1});
  if (ImGui::Button("E-STOP##panel", {-1, 30})) emergencyStop();
  ImGui::PopStyleColor(2);
  ImGui::TextDisabled("6 (View > Camera and arm) shows the arm and camera panels");
  ImGui::PopTextWrapPos();
}

// ---------------------------------------------------------------- [SECTION] arm panel

nlohmann::json Studio::armStatus() {
  if (arm_override_) return *arm_override_;
  const double now = nowSeconds();
  if (now - arm_status_at_ > 0.1) {  // ~10 Hz: status() takes the world's lock
    arm_status_ = engine_.session().backendStatus();
    arm_status_at_ = now;
  }
  return arm_status_;
}

void Studio::drawArm(ImDrawList* dl, ImVec2 origin, ImVec2 size, const nlohmann::json& st) {
  const nlohmann::json arm = st.contains("arm") && st["arm"].is_object() ? st["arm"] : nlohmann::json::object();
  const auto frames = points3(arm.value("frames", nlohmann::json::array()));
  const auto waypoints = points3(arm.value("waypoints", nlohmann::json::array()));
  std::vector<std::array<double, 3>> tool;
  if (arm.contains("tool") && isNumberArray(arm["tool"], 3))
    tool.push_back({arm["tool"][0].get<double>(), arm["tool"][1].get<double>(), arm["tool"][2].get<double>()});
  // one scale for both views, so lengths compare; each view fits its own extent
  Box2 side{1e9, 1e9, -1e9, -1e9}, top{1e9, 1e9, -1e9, -1e9};
  auto grow = [](Box2& b, double x, double y) {
    b.xmin = std::min(b.xmin, x); b.xmax = std::max(b.xmax, x);
    b.ymin = std::min(b.ymin, y); b.ymax = std::max(b.ymax, y);
  };
  // the table (status "table": its frame's origin in the arm frame, z = the surface, yaw, workspace)
  std::vector<std::array<double, 3>> table;  // the workspace's corners in the arm frame
  if (st.contains("table") && st["table"].is_object()) {
    const auto& t = st["table"];
    if (t.contains("origin") && isNumberArray(t["origin"], 3) && t.contains("workspace") && isNumberArray(t["workspace"], 4)) {
      const double yaw = get<double>(t, "yaw", 0.0), c = std::cos(yaw), sn = std::sin(yaw);
      const double ox = t["origin"][0], oy = t["origin"][1], oz = t["origin"][2];
      const double x0 = t["workspace"][0], y0 = t["workspace"][1], x1 = t["workspace"][2], y1 = t["workspace"][3];
      for (auto [u, w] : {std::pair{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}})
        table.push_back({ox + c * u - sn * w, oy + sn * u + c * w, oz});
    }
  }
  using Points = std::vector<std::array<double, 3>>;
  for (const Points* set : std::initializer_list<const Points*>{&frames, &waypoints, &tool, &table})
    for (const auto& p : *set) {
      grow(side, p[0], p[2]);
      grow(top, p[0], p[1]);
    }
  const float half = std::floor((size.x - 8) * 0.5f);
  View2D views[2];
  const char* titles[2] = {"side view (x–z)", "top view (x–y)"};
  for (int k = 0; k < 2; ++k) {
    View2D& v = views[k];
    v.origin = {origin.x + k * (half + 8), origin.y};
    v.size = {half, size.y};
    dl->AddRectFilled(v.origin, {v.origin.x + v.size.x, v.origin.y + v.size.y}, IM_COL32(30, 32, 38, 255));
    dl->AddText({v.origin.x + 6, v.origin.y + 4}, IM_COL32(200, 200, 200, 255), titles[k]);
  }
  if (frames.empty()) return;
  Box2 b[2] = {side, top};
  double scale = 1e9;
  for (int k = 0; k < 2; ++k) {
    const double m = 0.1 * std::max({b[k].xmax - b[k].xmin, b[k].ymax - b[k].ymin, 0.05});
    b[k] = {b[k].xmin - m, b[k].ymin - m, b[k].xmax + m, b[k].ymax + m};
    views[k].fit(b[k]);
    scale = std::min(scale, views[k].scale);
  }
  for (int k = 0; k < 2; ++k) {
    View2D& v = views[k];
    v.scale = scale;
    dl->PushClipRect(v.origin, {v.origin.x + v.size.x, v.origin.y + v.size.y}, true);
    auto at = [&](const std::array<double, 3>& p) { return v.toScreen({p[0], k == 0 ? p[2] : p[1]}); };
    if (table.size() == 4) {  // the table: its surface in the side view, the workspace from above
      std::vector<ImVec2> q;
      for (const auto& p : table) q.push_back(at(p));
      if (k == 1) {
        dl->AddConvexPolyFilled(q.data(), 4, IM_COL32(236, 232, 218, 60));
        dl->AddPolyline(q.data(), 4, IM_COL32(200, 200, 190, 255), ImDrawFlags_Closed, 1.5f);
      } else {
        float lo = q[0].x, hi = q[0].x;
        for (const ImVec2& e : q) lo = std::min(lo, e.x), hi = std::max(hi, e.x);
        dl->AddLine({lo, q[0].y}, {hi, q[0].y}, IM_COL32(200, 200, 190, 255), 3.0f);
        dl->AddText({lo, q[0].y + 3}, IM_COL32(170, 170, 160, 255), "table");
      }
    } else if (k == 0 && !waypoints.empty()) {  // no table given: the push height (the lowest waypoint)
      double z = waypoints[0][2];
      for (const auto& p : waypoints) z = std::min(z, p[2]);
      ImVec2 a = v.toScreen({b[0].xmin - 1, z}), c = v.toScreen({b[0].xmax + 1, z});
      dl->AddLine(a, c, IM_COL32(120, 120, 120, 255), 1.0f);
      dl->AddText({v.origin.x + 6, a.y + 2}, IM_COL32(150, 150, 150, 255), "push height");
    }
    if (waypoints.size() > 1) {
      std::vector<ImVec2> w;
      for (const auto& p : waypoints) w.push_back(at(p));
      dl->AddPolyline(w.data(), int(w.size()), kArmWaypoint, 0, 1.5f);
    }
    for (const auto& p : waypoints) {
      ImVec2 q = at(p);
      dl->AddLine({q.x - 5, q.y - 5}, {q.x + 5, q.y + 5}, kArmWaypoint, 2.0f);
      dl->AddLine({q.x - 5, q.y + 5}, {q.x + 5, q.y - 5}, kArmWaypoint, 2.0f);
    }
    std::vector<ImVec2> pts;
    for (const auto& p : frames) pts.push_back(at(p));
    dl->AddPolyline(pts.data(), int(pts.size()), kArmLink, 0, 6.0f);
    for (const ImVec2& q : pts) dl->AddCircleFilled(q, 4.0f, kArmJoint);
    for (const auto& p : tool) {  // the pusher: from the flange (frame 6) to its tip
      dl->AddLine(pts.back(), at(p), IM_COL32(210, 210, 210, 255), 2.5f);
      dl->AddCircle(at(p), 7.0f, IM_COL32(255, 80, 80, 255), 0, 2.0f);
    }
    dl->PopClipRect();
  }
}

void Studio::armView() {
  if (!ImGui::Begin("Arm", nullptr, settings_.layout == Layout::Free ? 0 : ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize |
                                                                              ImGuiWindowFlags_NoCollapse)) {
    ImGui::End();
    return;
  }
  arm_frame_ = frame_no_;
  // the E-STOP first: always there, always enabled, whatever the backend says
  ImGui::PushStyleColor(ImGuiCol_Button, ImVec4{0.80f, 0.05f, 0.05f, 1});
  ImGui::PushStyleColor(ImGuiCol_ButtonHovered, ImVec4{0.95f, 0.15f, 0.1f, 1});
  ImGui::PushStyleColor(ImGuiCol_ButtonActive, ImVec4{1, 0.3f, 0.2f, 1});
  if (ImGui::Button("E-STOP", {-1, 46})) emergencyStop();
  estop_min_ = ImGui::GetItemRectMin();
  estop_max_ = ImGui::GetItemRectMax();
  ImGui::PopStyleColor(3);
  nlohmann::json st = armStatus();
  auto snap = engine_.snapshot();
  const bool sim = !arm_override_ && snap->backend == "sim";
  if (sim) {
    ImGui::Text("backend: Sim");
    ImGui::TextDisabled("simulation: no arm");
    ImGui::TextDisabled("(choose the rig backend in the Backend tab to drive the Puma)");
    arm_origin_ = ImGui::GetCursorScreenPos();
    arm_size_ = {0, 0};
    // how the Puma would execute the chosen push (planned here, nothing moves)
    const RunFrame f = shownRun();
    if (f.push && snap->scene) {
      const nlohmann::json key = {f.push->start.x, f.push->start.y, f.push->delta.x, f.push->delta.y, snap->version, replay_index_};
      if (key != arm_preview_key_) {
        try {
          arm_preview_ = engine_.session().execute({{"cmd", "arm_preview"}, {"start_x", f.push->start.x},
                                                    {"start_y", f.push->start.y}, {"dx", f.push->delta.x},
                                                    {"dy", f.push->delta.y}, {"x", f.sensed.x}, {"y", f.sensed.y},
                                                    {"theta_deg", radToDeg(f.sensed.theta)}});
        } catch (const std::exception& e) {
          arm_preview_ = {{"kind", "preview"}, {"ok", false}, {"reason", e.what()}};
        }
        arm_preview_key_ = key;
      }
      ImGui::Separator();
      ImGui::Text("preview: the chosen push on the Puma (the arm_preview command)");
      if (!arm_preview_.value("ok", false))
        ImGui::TextColored(kError, "the arm would refuse it: %s", arm_preview_.value("reason", std::string()).c_str());
      else
        ImGui::Text("%.1f s of motion; the arm at the end of the descent", arm_preview_.value("duration_s", 0.0));
      arm_origin_ = ImGui::GetCursorScreenPos();
      arm_size_ = ImGui::GetContentRegionAvail();
      arm_size_.y = std::max(arm_size_.y, 60.0f);
      ImGui::Dummy(arm_size_);
      drawArm(ImGui::GetWindowDrawList(), arm_origin_, arm_size_, arm_preview_);
    } else {
      arm_preview_ = nlohmann::json::object();
    }
    ImGui::End();
    return;
  }
  const std::string link = get<std::string>(st, "link", "down");
  const ImVec4 lc = link == "up" ? ImVec4{0.3f, 0.9f, 0.4f, 1} : link == "connecting" ? ImVec4{1, 0.85f, 0.2f, 1} : kError;
  ImGui::Text("%s at %s", get<std::string>(st, "kind", snap->backend).c_str(), get<std::string>(st, "address", "?").c_str());
  ImGui::Text("link");
  ImGui::SameLine();
  ImGui::TextColored(lc, "%s", link.c_str());
  ImGui::SameLine();
  ImGui::Text("  heartbeat %s", heartbeatText(get<double>(st, "heartbeat_age_ms", -1)).c_str());
  if (get<bool>(st, "estop", false)) ImGui::TextColored(kError, "E-STOP engaged");
  if (st.contains("faults") && st["faults"].is_array() && !st["faults"].empty()) {
    for (const auto& f : st["faults"]) ImGui::TextColored(kError, "fault: %s", f.is_string() ? f.get<std::string>().c_str() : f.dump().c_str());
  }
  const std::string last_error = get<std::string>(st, "last_error", "");
  if (!last_error.empty()) ImGui::TextColored(kError, "last error: %s", last_error.c_str());
  const nlohmann::json arm = st.contains("arm") && st["arm"].is_object() ? st["arm"] : nlohmann::json::object();
  const float progress = float(std::clamp(get<double>(arm, "trajectory_progress", 0.0), 0.0, 1.0));
  char pl[64];
  std::snprintf(pl, sizeof pl, "trajectory %.0f%%%s", progress * 100, get<bool>(arm, "moving", false) ? " (moving)" : "");
  ImGui::ProgressBar(progress, {-1, 0}, pl);
  if (arm.contains("joints") && arm["joints"].is_array()) {
    std::string js;
    char b[24];
    for (const auto& q : arm["joints"])
      if (q.is_number()) {
        std::snprintf(b, sizeof b, "%s%.1f°", js.empty() ? "" : "  ", radToDeg(q.get<double>()));
        js += b;
      }
    ImGui::Text("joints %s", js.c_str());
  }
  ImGui::Text("queue %d, pushes %d", get<int>(arm, "queue", 0), get<int>(st, "pushes", 0));
  if (st.contains("camera") && st["camera"].is_object()) {
    const auto& c = st["camera"];
    ImGui::Text("camera: %d frames, last %.0f ms ago%s", get<int>(c, "frames", 0), get<double>(c, "age_ms", -1),
                get<bool>(c, "stale", false) ? " (STALE)" : "");
  }
  arm_origin_ = ImGui::GetCursorScreenPos();
  arm_size_ = ImGui::GetContentRegionAvail();
  arm_size_.y = std::max(arm_size_.y, 60.0f);
  ImGui::Dummy(arm_size_);
  if (!arm.contains("frames") || !arm["frames"].is_array()) ImGui::GetWindowDrawList()->AddText(arm_origin_, IM_COL32(200, 200, 200, 255), "no arm pose yet");
  else drawArm(ImGui::GetWindowDrawList(), arm_origin_, arm_size_, st);
  ImGui::End();
}

// ---------------------------------------------------------------- [SECTION] camera panel

void Studio::cameraClick(Vec2 pixel) {
  auto v = camera_.latest();
  if (!v || !v->frame || !v->calibration.contains("image_to_table")) {
    status_ = "camera: no frame to click on";
    return;
  }
  camera_click_px_ = pixel;
  try {
    camera_click_table_ = imageToTable(*v, pixel);
    char b[128];
    std::snprintf(b, sizeof b, "camera pixel (%.0f, %.0f) = table (%.1f, %.1f) mm", pixel.x, pixel.y, camera_click_table_->x * 1000,
                  camera_click_table_->y * 1000);
    status_ = b;
  } catch (const std::exception& e) {
    camera_click_table_.reset();
    status_ = std::string("camera: ") + e.what();
  }
}

void Studio::cameraView() {
  // the frame is the table seen from below (as the rig's camera looks up through it): mirrored
  if (!ImGui::Begin("Camera: seen from under the table (mirrored)###Camera", nullptr, settings_.layout == Layout::Free ? 0 : ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize |
                                                                                 ImGuiWindowFlags_NoCollapse)) {
    ImGui::End();
    return;
  }
  camera_frame_ = frame_no_;
  auto snap = engine_.snapshot();
  camera_.poll(engine_.session(), snap->version);
  auto view = camera_.latest();
  if (!view) {
    ImGui::TextDisabled(camera_.busy() ? "taking the first frame..." : "no frame yet");
    ImGui::End();
    return;
  }
  ImGui::Text("%s camera, %d × %d, %zu found in %.1f ms", view->source.c_str(), view->frame ? view->frame->width : 0,
              view->frame ? view->frame->height : 0, view->detections.size(), view->detect_ms);
  if (!view->message.empty()) ImGui::TextColored(kError, "%s", view->message.c_str());
  if (!view->frame || view->frame->width <= 0) {
    ImGui::End();
    return;
  }
  const GrayImage& f = *view->frame;
  if (camera_tex_version_ != camera_.version()) {
    std::vector<uint8_t> rgba(size_t(f.width) * f.height * 4);
    for (size_t i = 0; i < f.pixels.size() && i * 4 + 3 < rgba.size(); ++i) {
      rgba[i * 4] = rgba[i * 4 + 1] = rgba[i * 4 + 2] = f.pixels[i];
      rgba[i * 4 + 3] = 255;
    }
    camera_tex_.upload(f.width, f.height, rgba.data());
    camera_tex_version_ = camera_.version();
  }
  ImVec2 avail = ImGui::GetContentRegionAvail();
  avail.y -= ImGui::GetTextLineHeightWithSpacing() * 2;
  const float s = std::max(0.05f, std::min(avail.x / float(f.width), avail.y / float(f.height)));
  const ImVec2 o = ImGui::GetCursorScreenPos();
  camera_img_origin_ = o;
  camera_img_scale_ = s;
  // the texture's first row is the image's top row (uploaded as is)
  ImGui::Image((ImTextureID)(intptr_t)camera_tex_.id, {f.width * s, f.height * s}, {0, 0}, {1, 1});
  const bool hovered = ImGui::IsItemHovered();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  auto toScreen = [&](double u, double v) { return ImVec2{o.x + float(u) * s, o.y + float(v) * s}; };
  dl->PushClipRect(o, {o.x + f.width * s, o.y + f.height * s}, true);
  // calibration points
  if (view->calibration.contains("points") && view->calibration["points"].is_array())
    for (const auto& p : view->calibration["points"]) {
      if (!p.contains("image") || !isNumberArray(p["image"], 2)) continue;
      ImVec2 q = toScreen(p["image"][0].get<double>(), p["image"][1].get<double>());
      dl->AddLine({q.x - 6, q.y}, {q.x + 6, q.y}, kCalibration, 1.5f);
      dl->AddLine({q.x, q.y - 6}, {q.x, q.y + 6}, kCalibration, 1.5f);
      dl->AddCircle(q, 4, kCalibration, 0, 1.0f);
    }
  // detections: outline, reference point, heading, label
  for (const auto& d : view->detections) {
    if (!d.is_object()) continue;
    const bool amb = d.value("ambiguous", false);
    const ImU32 c = amb ? kAmbiguous : kDetection;
    std::vector<ImVec2> pts;
    if (d.contains("outline_px") && d["outline_px"].is_array())
      for (const auto& p : d["outline_px"])
        if (isNumberArray(p, 2)) pts.push_back(toScreen(p[0].get<double>(), p[1].get<double>()));
    if (pts.size() >= 2) dl->AddPolyline(pts.data(), int(pts.size()), c, ImDrawFlags_Closed, amb ? 1.5f : 2.5f);
    if (amb)  // ambiguous: dots on the vertices as well, so they read apart without colour
      for (const ImVec2& q : pts) dl->AddCircle(q, 4, c, 0, 1.5f);
    const double x = d.value("x_px", 0.0), y = d.value("y_px", 0.0), th = degToRad(d.value("theta_deg", 0.0));
    ImVec2 r = toScreen(x, y);
    dl->AddCircleFilled(r, 4, c);
    dl->AddLine(r, {r.x + 22 * float(std::cos(th)), r.y + 22 * float(std::sin(th))}, c, 2.0f);
    char label[128];
    std::snprintf(label, sizeof label, "%s θ %s score %.2f%s", d.value("model", std::string("?")).c_str(),
                  degText(d.value("theta_deg", 0.0), 0).c_str(), d.value("score", 0.0), amb ? " AMBIGUOUS" : "");
    // beside the reference point, but kept whole inside the frame (a part near its edge would cut it)
    const ImVec2 ts = ImGui::CalcTextSize(label);
    const float lx = std::max(o.x + 2, std::min(r.x + 10, o.x + f.width * s - ts.x - 4));
    const float ly = std::max(o.y + 2, std::min(r.y + 7, o.y + f.height * s - ts.y - 3));
    dl->AddRectFilled({lx - 2, ly - 1}, {lx + ts.x + 2, ly + 1 + ImGui::GetTextLineHeight()}, IM_COL32(0, 0, 0, 170));
    dl->AddText({lx, ly}, c, label);
  }
  if (camera_click_px_) {
    ImVec2 q = toScreen(camera_click_px_->x, camera_click_px_->y);
    dl->AddCircle(q, 8, IM_COL32(255, 255, 255, 255), 0, 2.0f);
  }
  dl->PopClipRect();
  if (hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
    const ImVec2 m = ImGui::GetIO().MousePos;
    cameraClick({(m.x - o.x) / s, (m.y - o.y) / s});
  }
  if (camera_click_table_)
    ImGui::Text("clicked pixel (%.0f, %.0f): table (%.1f, %.1f) mm", camera_click_px_->x, camera_click_px_->y,
                camera_click_table_->x * 1000, camera_click_table_->y * 1000);
  else
    ImGui::TextDisabled("click the frame for the table point under it");
  ImGui::End();
}

} // namespace lcnp::ui
