#pragma once
// Scripted UI actions (--script FILE): a JSON list like
//   [{"action": "select_view", "view": "slice"}, {"action": "set_theta", "deg": 90},
//    {"action": "wait_cspace"}, {"action": "plan"}, {"action": "screenshot", "file": "a.png"}]
// so tests drive the studio without a person. The whole script is checked before the window opens:
// an unknown action or a missing field is an InputError (exit 2).
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace lcnp::ui {

class Studio;

struct ScriptAction {
  std::string name;
  nlohmann::json args;
  std::string where;  // "file: action 3" for messages
};

/// Reads and checks a script file. Throws InputError(file, /index, reason).
std::vector<ScriptAction> loadScript(const std::string& file);
/// Names of the known actions with their fields, for --help.
std::string scriptHelp();

class ScriptPlayer {
 public:
  explicit ScriptPlayer(std::vector<ScriptAction> actions) : actions_(std::move(actions)) {}
  /// Runs actions at the start of a frame until one needs frames to pass. Returns false on an
  /// error (message in error()).
  bool beforeFrame(Studio& studio);
  /// Between the platform backend's NewFrame and ImGui::NewFrame: applies scripted mouse input
  /// (ImGui 1.86 has no input events: io.MousePos / MouseDown / MouseWheel are set directly).
  void injectInput();
  /// Called after a frame was drawn; a pending screenshot is handed to the studio here.
  void afterFrame(Studio& studio);
  bool done() const { return next_ >= actions_.size() && wait_frames_ == 0; }
  const std::string& error() const { return error_; }

 private:
  std::vector<ScriptAction> actions_;
  size_t next_ = 0;
  int wait_frames_ = 0;
  std::string pending_shot_;
  std::string error_;
  bool mouse_active_ = false, mouse_down_ = false;
  float mouse_x_ = 0, mouse_y_ = 0, wheel_ = 0;
  bool shift_ = false;
  int key_ = 0, key_phase_ = 0;  // 1: press in the next frame, 2: release in the next
  bool key_ctrl_ = false, key_shift_ = false;
};

} // namespace lcnp::ui
