#include "ui/settings.h"

#include "core/scene/json_read.h"
#include "core/util/files.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace lcnp::ui {

const char* layoutName(Layout l) {
  switch (l) {
    case Layout::Tiled: return "tiled";
    case Layout::Table: return "table";
    case Layout::Slice: return "slice";
    case Layout::Facets: return "facets";
    case Layout::Free: return "free";
    case Layout::Hardware: return "hardware";
  }
  return "tiled";
}

bool parseLayout(const std::string& s, Layout& out) {
  for (Layout l : {Layout::Tiled, Layout::Table, Layout::Slice, Layout::Facets, Layout::Free, Layout::Hardware})
    if (s == layoutName(l)) { out = l; return true; }
  if (s == "editor") { out = Layout::Table; return true; }
  return false;
}

std::string configDir() {
  std::filesystem::path base;
  if (const char* x = std::getenv("XDG_CONFIG_HOME"); x && *x) base = x;
  else if (const char* h = std::getenv("HOME"); h && *h) base = std::filesystem::path(h) / ".config";
  else return "";
  std::filesystem::path dir = base / "lcnp-studio";
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  return ec ? "" : dir.string();
}

Settings loadSettings(const std::string& dir) {
  Settings s;
  if (dir.empty()) return s;
  nlohmann::json j;
  try {
    j = jsonread::parseFile((std::filesystem::path(dir) / "settings.json").string());
  } catch (const InputError&) {
    return s;  // missing or damaged settings: the defaults
  }
  if (!j.is_object()) return s;
  auto get = [&](const char* k, auto& v) {
    if (j.contains(k)) try { v = j[k].get<std::decay_t<decltype(v)>>(); } catch (...) {}
  };
  std::string layout;
  get("layout", layout);
  parseLayout(layout, s.layout);
  get("theta_deg", s.theta_deg);
  get("show_grid", s.show_grid);
  get("show_boundary", s.show_boundary);
  get("show_legend", s.show_legend);
  get("show_plane", s.show_plane);
  get("cutaway", s.cutaway);
  get("follow", s.follow);
  get("snap", s.snap);
  get("panel_width", s.panel_width);
  get("window_w", s.window_w);
  get("window_h", s.window_h);
  get("recent", s.recent);
  get("last_scene", s.last_scene);
  if (j.contains("camera") && j["camera"].is_object()) {
    const auto& c = j["camera"];
    s.camera.yaw = c.value("yaw", s.camera.yaw);
    s.camera.pitch = c.value("pitch", s.camera.pitch);
    s.camera.distance = c.value("distance", s.camera.distance);
  }
  s.panel_width = std::clamp(s.panel_width, 200.0f, 600.0f);
  s.window_w = std::clamp(s.window_w, 320, 8192);
  s.window_h = std::clamp(s.window_h, 240, 8192);
  return s;
}

bool saveSettings(const std::string& dir, const Settings& s) {
  if (dir.empty()) return false;
  nlohmann::json j = {{"layout", layoutName(s.layout)}, {"theta_deg", s.theta_deg},
                      {"show_grid", s.show_grid}, {"show_boundary", s.show_boundary},
                      {"show_legend", s.show_legend}, {"show_plane", s.show_plane}, {"cutaway", s.cutaway}, {"follow", s.follow}, {"snap", s.snap},
                      {"panel_width", s.panel_width}, {"window_w", s.window_w}, {"window_h", s.window_h},
                      {"recent", s.recent}, {"last_scene", s.last_scene},
                      {"camera", {{"yaw", s.camera.yaw}, {"pitch", s.camera.pitch}, {"distance", s.camera.distance}}}};
  try {
    writeFileAtomic((std::filesystem::path(dir) / "settings.json").string(), j.dump(2) + "\n");
    return true;
  } catch (...) {
    return false;
  }
}

void addRecent(Settings& s, const std::string& path) {
  s.recent.erase(std::remove(s.recent.begin(), s.recent.end(), path), s.recent.end());
  s.recent.insert(s.recent.begin(), path);
  if (s.recent.size() > 8) s.recent.resize(8);
}

} // namespace lcnp::ui
