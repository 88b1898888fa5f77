#pragma once
// The studio's state and its one frame of UI. [SECTION] index of the sources:
//   studio.cpp          lifecycle, files (open/save/unsaved guard), menus, shortcuts, side panel, modals
//   views.cpp           table view (with the editor's mouse handling), slice view, facet view, run overlay
//   engine_adapter.cpp  the only door to the engine: lcnp::Session (plus the facet mesh for drawing)
//   editor.cpp          scene edits and the undo/redo stack (scene snapshots)
//   facet_renderer.cpp  OpenGL 3.3 core rendering of the 3-D view into a texture
//   script.cpp          scripted UI actions for tests (--script)
//   settings.cpp        settings.json beside imgui.ini
//   main.cpp            command line, GLFW/ImGui setup, the frame loop, screenshots
// What is drawn comes from core/view (plain data, shared with the web client).
#include "core/view/cspace_view.h"
#include "core/view/scene_view.h"
#include "ui/editor.h"
#include "ui/engine_adapter.h"
#include "ui/facet_renderer.h"
#include "ui/settings.h"

#include <imgui.h>
#include <nlohmann/json.hpp>

#include <functional>
#include <memory>
#include <optional>
#include <string>

struct GLFWwindow;

namespace lcnp::ui {

/// Pan/zoom of a 2-D view: world (metres) ↔ screen pixels, y up.
struct View2D {
  ImVec2 origin{0, 0}, size{1, 1};  // the canvas on screen
  double scale = 0;                 // pixels per metre; 0 = fit on the next frame
  Vec2 centre;                      // world point at the canvas centre
  ImVec2 toScreen(Vec2 p) const;
  Vec2 toWorld(ImVec2 s) const;
  void fit(const Box2& b);
};

enum class Tool { Select, Place, Wall };

class Studio {
 public:
  Studio(GLFWwindow* window, Settings settings, std::string settings_dir, bool scripted);
  ~Studio();

  // ---- files
  /// Loads a scene file (or a library name); on error keeps the current scene and returns false.
  bool open(const std::string& path, std::string* error = nullptr);
  /// Saves to path (or the current file when empty); false with a message on failure.
  bool save(const std::string& path = "", std::string* error = nullptr);
  bool dirty() const { return dirty_; }
  const std::string& file() const { return file_; }
  /// Open a file dropped on the window (asks about unsaved changes first).
  void requestOpen(const std::string& path);
  /// The window's close button / Quit: asks about unsaved changes; true when it may close now.
  bool requestQuit();
  bool quitRequested() const { return quit_now_; }

  // ---- one frame
  void frame();
  void setScreenshotRequest(const std::string& file) { screenshot_request_ = file; }
  std::string takeScreenshotRequest() { std::string s; s.swap(screenshot_request_); return s; }
  void setStatus(const std::string& msg) { status_ = msg; }

  // ---- state that scripts and menus drive
  EngineAdapter& engine() { return engine_; }
  Settings& settings() { return settings_; }
  const Scene& scene() const { return scene_; }
  void setTheta(double deg);
  void setLayout(Layout l) { settings_.layout = l; relayout_ = true; }
  void setTask(int t);
  void plan(SearchKind kind);
  void select(const std::string& id) { selected_ = id; }
  const std::string& selected() const { return selected_; }
  /// Applies an edit: records the undo snapshot, marks dirty, hands the scene to the engine.
  void edit(const std::function<void(Scene&)>& change);
  void undo();
  void redo();
  void deleteSelected();
  void duplicateSelected();
  void rotateSelected(double dtheta);
  /// Moves the selected thing (obstacle, object's start, goal ghost) to a pose.
  bool moveTo(const std::string& id, const Pose2& pose, bool goal);
  void placeShape(const std::string& shape, const Pose2& pose);
  void showHelp(bool on) { show_help_ = on; }
  /// Turns the 3-D camera by this many radians every frame (demos, render-rate measurements).
  void setSpin(float radians_per_frame) { spin_ = radians_per_frame; }
  /// Sets a 2-D view's zoom: "table" or "slice", the world point at its centre, pixels per metre.
  bool setView2D(const std::string& which, Vec2 centre, double scale);
  std::optional<Cell> currentCellForScript() const { return currentCell(); }
  void fitViews() { table_view_.scale = 0; slice_view_.scale = 0; }
  void saveSettingsNow();
  /// Where each view was drawn in the last frame, and its world ↔ pixel mapping, as JSON (written
  /// beside scripted screenshots so tests can find things in the picture).
  nlohmann::json viewGeometry() const;

 private:
  // studio.cpp
  void applyScene(Scene s, const std::string& file, bool clean);
  void menuBar();
  void shortcuts();
  void sidePanel();
  void statusBar();
  void modals();
  void helpOverlay();
  void layoutWindow(const char* name, ImVec2 pos, ImVec2 size);
  // views.cpp
  void tableView();
  void sliceView();
  void facetView();
  void tableInput(const SceneDrawing& d, bool hovered);
  void drawLegend(ImDrawList* dl, ImVec2 at, float width, std::initializer_list<Role> roles);
  float legendHeight() const;
  void drawContextPanel();
  std::optional<Cell> currentCell() const;
  /// The object's pose during a run (true pose when the world knows it), else nullopt.
  std::optional<Pose2> currentPose() const;
  /// The found path to draw, or null.
  std::shared_ptr<const PlannedPath> shownPath() const;
  void runPanel();
  void drawRunOverlay(ImDrawList* dl, const View2D& v);
  int shownSlice() const;

  GLFWwindow* window_;
  std::string settings_dir_;
  bool scripted_;
  Settings settings_;
  EngineAdapter engine_;
  EditHistory history_;
  Scene scene_;
  int task_ = 0;
  std::string file_;
  bool dirty_ = false;
  std::string status_;
  std::string screenshot_request_;
  bool relayout_ = true;
  bool show_help_ = false;
  bool show_about_ = false;
  bool quit_now_ = false;
  bool first_open_ = true;

  // modals
  bool open_modal_ = false, save_as_modal_ = false, unsaved_modal_ = false;
  std::function<void()> after_unsaved_;  // what to do once saved or discarded
  char path_buf_[1024] = {0};
  std::string modal_error_;

  // editor
  Tool tool_ = Tool::Select;
  std::string selected_;
  std::string place_shape_;
  char palette_filter_[64] = {0};
  std::vector<std::string> shapes_;
  enum class Drag { None, Move, Rotate, Pan, Wall } drag_ = Drag::None;
  int drag_obstacle_ = -1;   // what a Move/Rotate drag changes: an obstacle, or a task's start/goal
  int drag_task_ = -1;
  bool drag_goal_ = false;
  Vec2 drag_offset_;         // grabbed point → the dragged thing's reference point
  Vec2 drag_last_;
  Vec2 wall_from_;
  double drag_angle_ = 0;
  Polygon place_preview_;    // the palette shape being placed (object frame)
  std::string place_preview_id_;
  void panZoom(View2D& v, bool hovered, bool allow_wheel_zoom);
  void applyDragPose(Vec2 target);
  void applyDragRotation(double dtheta);

  // views
  View2D table_view_, slice_view_;
  FacetRenderer facets_;
  uint64_t facet_version_ = ~0ull;
  Texture slice_tex_;
  uint64_t slice_version_ = ~0ull;
  int slice_k_ = -1;
  SliceDrawing slice_;
  float spin_ = 0;
  uint64_t followed_ = 0;                             // snapshot version the slice last followed
  std::shared_ptr<const PlannedPath> reported_path_;  // the path last reported in the status bar
  int frame_no_ = 0;
  int table_frame_ = -1, slice_frame_ = -1, facet_frame_ = -1;  // last frame each view was drawn
  ImVec2 facet_origin_{0, 0}, facet_size_{0, 0};
};

} // namespace lcnp::ui
