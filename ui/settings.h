#pragma once
// Settings that persist between runs: a small JSON file beside imgui.ini in
// $XDG_CONFIG_HOME/lcnp-studio/ (or ~/.config/lcnp-studio/).
#include "ui/facet_renderer.h"

#include <string>
#include <vector>

namespace lcnp::ui {

enum class Layout { Tiled, Table, Slice, Facets, Free, Hardware };
const char* layoutName(Layout l);                      // "tiled", "table", "slice", "facets", "free", "hardware"
bool parseLayout(const std::string& s, Layout& out);   // also accepts "editor" for table

struct Settings {
  Layout layout = Layout::Tiled;
  double theta_deg = 0;
  bool show_grid = true;
  bool show_boundary = true;
  bool show_legend = true;
  bool show_plane = true;
  bool cutaway = true;
  bool follow = true;  // the θ slice follows the run's current cell
  bool snap = false;
  float panel_width = 310;
  int window_w = 1280, window_h = 800;
  OrbitCamera camera;
  std::vector<std::string> recent;  // most recent first
  std::string last_scene;
};

/// The settings folder (created on demand); "" when neither variable is set.
std::string configDir();
/// Reads settings.json from dir; defaults for what is missing or unreadable.
Settings loadSettings(const std::string& dir);
/// Writes settings.json atomically; returns false (quietly) when it cannot.
bool saveSettings(const std::string& dir, const Settings& s);
void addRecent(Settings& s, const std::string& path);

} // namespace lcnp::ui
