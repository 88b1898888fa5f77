// lcnp-studio: command line, GLFW + ImGui setup, the frame loop, screenshots.
#include "core/car/car_scene.h"
#include "core/scene/scene_io.h"
#include "core/util/error.h"
#include "core/util/files.h"
#include "ui/clipped_text.h"
#include "ui/gl.h"
#include "ui/script.h"
#include "ui/studio.h"

#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>
#include <stb_image_write.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <cerrno>
#include <cstring>
#include <unistd.h>
#include <vector>

using namespace lcnp;
using namespace lcnp::ui;

namespace {

const char* kUsage =
    "usage: lcnp-studio [SCENE.json | ENVIRONMENT | CAR-SCENE] [options]\n"
    "  Opens the scene (default: the peg-in-hole environment) in the LCNP Studio window; a car scene\n"
    "  (assets/car/, e.g. parallel-park, or a lcnp-car-scene/1 file) opens in the car domain.\n"
    "options:\n"
    "  --window-size WxH   window size in pixels (default: last size, or 1280x800)\n"
    "  --frames N          scripted mode: render N frames (after the script), then exit\n"
    "  --screenshot FILE   scripted mode: write the last frame as a PNG\n"
    "  --script FILE       scripted mode: play a JSON list of UI actions (see below)\n"
    "  --fps               print the frame rate of the last N frames (vsync off)\n"
    "  --persist           in scripted mode, still read and write the settings\n"
    "  --port P            with no display, the port of the web client served instead (default 8080)\n"
    "  --help              this text\n"
    "Settings and imgui.ini live in $XDG_CONFIG_HOME/lcnp-studio (or ~/.config/lcnp-studio).\n"
    "Script actions:\n";

struct Options {
  std::string scene;
  int width = 0, height = 0;
  int frames = -1;
  std::string screenshot, script;
  bool fps = false, persist = false;
  std::string port = "8080";  // for the web client when there is no display
  bool scripted() const { return frames >= 0 || !screenshot.empty() || !script.empty(); }
};

Options parseArgs(int argc, char** argv) {
  Options o;
  auto value = [&](int& i, const char* flag) -> std::string {
    if (i + 1 >= argc) throw InputError("", "", std::string(flag) + " needs a value");
    return argv[++i];
  };
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::printf("%s%s", kUsage, scriptHelp().c_str());
      std::exit(0);
    } else if (a == "--window-size") {
      std::string v = value(i, "--window-size");
      if (std::sscanf(v.c_str(), "%dx%d", &o.width, &o.height) != 2 || o.width < 64 || o.height < 64 ||
          o.width > 8192 || o.height > 8192)
        throw InputError("", "", "--window-size wants WxH, e.g. 1280x800 (got \"" + v + "\")");
    } else if (a == "--frames") {
      std::string v = value(i, "--frames");
      char* end = nullptr;
      long n = std::strtol(v.c_str(), &end, 10);
      if (!end || *end || n < 0 || n > 1000000) throw InputError("", "", "--frames wants a count (got \"" + v + "\")");
      o.frames = int(n);
    } else if (a == "--screenshot") {
      o.screenshot = value(i, "--screenshot");
    } else if (a == "--script") {
      o.script = value(i, "--script");
    } else if (a == "--fps") {
      o.fps = true;
    } else if (a == "--persist") {
      o.persist = true;
    } else if (a == "--port") {
      o.port = value(i, "--port");
    } else if (!a.empty() && a[0] == '-') {
      throw InputError("", "", "unknown option " + a + " (see --help)");
    } else if (o.scene.empty()) {
      o.scene = a;
    } else {
      throw InputError("", "", "more than one scene given: " + o.scene + " and " + a);
    }
  }
  return o;
}

std::string g_glfw_error;
void glfwError(int code, const char* msg) {
  g_glfw_error = "GLFW error " + std::to_string(code) + ": " + msg;
}

bool writeScreenshot(const std::string& file, int w, int h) {
  std::vector<unsigned char> px(size_t(w) * h * 3), flipped(px.size());
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  glReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, px.data());
  // GL's rows start at the bottom, PNG's at the top
  for (int y = 0; y < h; ++y) std::memcpy(&flipped[size_t(y) * w * 3], &px[size_t(h - 1 - y) * w * 3], size_t(w) * 3);
  std::string png;  // encoded in memory, then saved with writeFileAtomic (never a half-written shot)
  auto append = [](void* ctx, void* data, int size) { static_cast<std::string*>(ctx)->append(static_cast<char*>(data), size_t(size)); };
  if (!stbi_write_png_to_func(append, &png, w, h, 3, flipped.data(), w * 3)) return false;
  try {
    lcnp::writeFileAtomic(file, png);
  } catch (const std::exception&) {
    return false;
  }
  return true;
}

// DejaVu Sans when it is installed (θ, −, ×, ° need more than the built-in font's Latin-1)
void setFont() {
  static const ImWchar ranges[] = {0x0020, 0x00FF, 0x0370, 0x03FF, 0x2010, 0x2044, 0x2190, 0x21FF, 0x2200, 0x22FF, 0};
  for (const char* f : {"/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf", "/usr/share/fonts/TTF/DejaVuSans.ttf"})
    if (std::filesystem::exists(f)) {
      ImGui::GetIO().Fonts->AddFontFromFileTTF(f, 15.0f, nullptr, ranges);
      return;
    }
}

void setStyle() {
  ImGui::StyleColorsDark();
  ImGuiStyle& s = ImGui::GetStyle();
  s.WindowRounding = 0;
  s.FrameRounding = 3;
  s.GrabRounding = 3;
  s.WindowBorderSize = 1;
  s.ItemSpacing = {8, 5};
  s.Colors[ImGuiCol_WindowBg] = {0.11f, 0.12f, 0.14f, 1.0f};
  s.Colors[ImGuiCol_TitleBgActive] = {0.20f, 0.28f, 0.40f, 1.0f};
  s.Colors[ImGuiCol_TitleBg] = {0.16f, 0.19f, 0.24f, 1.0f};
}

// With no display, an interactive start serves the browser client instead: `lcnp serve`, found next
// to this program (installed) or in the build tree's app/ folder.
[[noreturn]] void serveInstead(const std::string& scene, const std::string& port) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  std::string lcnp;
  for (const auto& c : {self.parent_path() / "lcnp", self.parent_path().parent_path() / "app" / "lcnp"})
    if (!ec && std::filesystem::exists(c)) {
      lcnp = c.string();
      break;
    }
  if (lcnp.empty()) {
    std::fprintf(stderr, "lcnp-studio: and no lcnp executable was found next to it to serve the web client\n");
    std::exit(1);
  }
  std::fprintf(stderr, "lcnp-studio: no display, so serving the web client instead (%s serve)\n", lcnp.c_str());
  std::vector<std::string> args{lcnp, "serve", "--port", port};
  if (!scene.empty()) {
    args.push_back("--scene");
    args.push_back(scene);
  }
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  ::execv(lcnp.c_str(), argv.data());
  std::fprintf(stderr, "lcnp-studio: cannot start %s: %s\n", lcnp.c_str(), std::strerror(errno));
  std::exit(1);
}

} // namespace

int main(int argc, char** argv) {
  Options opt;
  std::vector<ScriptAction> script;
  try {
    opt = parseArgs(argc, argv);
    if (!opt.script.empty()) script = loadScript(opt.script);
    if (!opt.scene.empty()) {  // bad input fails before any window
      if (isPointSceneRef(opt.scene)) pointSceneNamed(opt.scene.substr(6));  // point:fig1-3, point:fig1-4b (§1.2)
      else if (isCarSceneRef(opt.scene)) loadCarScene(resolveCarScenePath(opt.scene));
      else loadScene(resolveScenePath(opt.scene));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lcnp-studio: %s\n", e.what());
    return 2;
  }
  const bool scripted = opt.scripted();
  const bool persist = !scripted || opt.persist;
  const std::string cfg = persist ? configDir() : "";
  Settings settings = persist ? loadSettings(cfg) : Settings{};
  if (opt.width) {
    settings.window_w = opt.width;
    settings.window_h = opt.height;
  } else if (scripted) {
    settings.window_w = 1280;
    settings.window_h = 800;
  }
  // the scene to open: the argument, else the default environment, else the last one
  std::string scene_arg = opt.scene;
  if (scene_arg.empty()) {
    try {
      scene_arg = resolveScenePath("peg-in-hole");
    } catch (const std::exception&) {
      if (!settings.last_scene.empty() && std::filesystem::exists(settings.last_scene)) scene_arg = settings.last_scene;
    }
  }

  glfwSetErrorCallback(glfwError);
  if (!glfwInit()) {
    std::fprintf(stderr,
                 "lcnp-studio: cannot open a window (%s).\n"
                 "  There is no display: set DISPLAY, or run under xvfb-run -a -s \"-screen 0 1280x800x24\" lcnp-studio ...,\n"
                 "  or use the browser client (lcnp serve) where it is built.\n",
                 g_glfw_error.empty() ? "glfwInit failed" : g_glfw_error.c_str());
    if (!scripted) serveInstead(scene_arg, opt.port);
    return 1;
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_SAMPLES, 0);
  GLFWwindow* window = glfwCreateWindow(settings.window_w, settings.window_h, "LCNP Studio", nullptr, nullptr);
  if (!window) {
    std::fprintf(stderr, "lcnp-studio: cannot create an OpenGL 3.3 core window (%s)\n", g_glfw_error.c_str());
    glfwTerminate();
    return 1;
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(scripted ? 0 : 1);  // scripted runs measure the renderer, not the display

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  static std::string ini;  // ImGui keeps the pointer
  ini = cfg.empty() ? "" : (std::filesystem::path(cfg) / "imgui.ini").string();
  io.IniFilename = ini.empty() ? nullptr : ini.c_str();
  setStyle();
  setFont();
  ImGui_ImplGlfw_InitForOpenGL(window, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");

  int code = 0;
  {
    auto studio = std::make_unique<Studio>(window, settings, cfg, scripted);
    glfwSetWindowUserPointer(window, studio.get());
    glfwSetDropCallback(window, [](GLFWwindow* w, int n, const char** paths) {
      std::vector<std::string> files(paths, paths + std::max(0, n));
      static_cast<Studio*>(glfwGetWindowUserPointer(w))->dropFiles(files);
    });
    if (!scene_arg.empty()) {
      std::string err;
      if (!studio->open(scene_arg, &err)) {
        std::fprintf(stderr, "lcnp-studio: %s\n", err.c_str());
        if (scripted || !opt.scene.empty()) code = 2;
      }
    } else {
      studio->setStatus("no default scene found: File > Open to load one");
    }

    ScriptPlayer player(std::move(script));
    int after_script = 0;  // frames drawn once the script is done
    const int frames = opt.frames >= 0 ? opt.frames : (scripted ? 2 : -1);
    auto t0 = std::chrono::steady_clock::now();
    double ms_ui = 0, ms_draw = 0, ms_swap = 0;  // per-phase totals over the measured frames
    while (code == 0) {
      glfwPollEvents();
      if (glfwWindowShouldClose(window) && !studio->requestQuit()) glfwSetWindowShouldClose(window, GLFW_FALSE);
      if (studio->quitRequested()) break;
      studio->engine().poll();
      if (!player.beforeFrame(*studio)) {
        std::fprintf(stderr, "lcnp-studio: %s\n", player.error().c_str());
        code = 2;
        break;
      }
      auto ta = std::chrono::steady_clock::now();
      ImGui_ImplOpenGL3_NewFrame();
      ImGui_ImplGlfw_NewFrame();
      player.injectInput();
      ImGui::NewFrame();
      studio->frame();
      ImGui::Render();
      auto tb = std::chrono::steady_clock::now();
      int fw, fh;
      glfwGetFramebufferSize(window, &fw, &fh);
      glViewport(0, 0, fw, fh);
      glClearColor(0.08f, 0.08f, 0.09f, 1.0f);
      glClear(GL_COLOR_BUFFER_BIT);
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
      const bool last = player.done() && frames >= 0 && after_script + 1 >= frames;
      std::string shot = studio->takeScreenshotRequest();
      if (shot.empty() && last && !opt.screenshot.empty()) shot = opt.screenshot;
      if (!shot.empty()) {
        if (writeScreenshot(shot, fw, fh)) {
          if (scripted) {  // the geometry of the frame in the picture, before the status changes
            std::printf("lcnp-studio: wrote %s (%dx%d)\n", shot.c_str(), fw, fh);
            try {
              nlohmann::json g = studio->viewGeometry();
              g["clipped_text"] = clippedText(ImGui::GetDrawData());
              writeFileAtomic(shot + ".json", g.dump(2) + "\n");
            } catch (const std::exception& e) {
              std::fprintf(stderr, "lcnp-studio: %s\n", e.what());
            }
          }
          studio->setStatus("screenshot " + shot);
        } else {
          std::fprintf(stderr, "lcnp-studio: cannot write %s\n", shot.c_str());
          if (scripted) code = 1;
        }
      }
      auto tc = std::chrono::steady_clock::now();
      glfwSwapBuffers(window);
      auto td = std::chrono::steady_clock::now();
      if (player.done() && after_script > 0) {
        using D = std::chrono::duration<double, std::milli>;
        ms_ui += D(tb - ta).count();
        ms_draw += D(tc - tb).count();
        ms_swap += D(td - tc).count();
      }
      player.afterFrame(*studio);
      if (player.done() && frames >= 0) {
        if (after_script == 0) t0 = std::chrono::steady_clock::now();
        if (++after_script >= frames) break;
      }
    }
    if (opt.fps && after_script > 1) {
      glFinish();
      double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      int fw, fh;
      glfwGetFramebufferSize(window, &fw, &fh);
      std::printf("lcnp-studio: fps %.1f (%d frames at %dx%d in %.3f s, %s)\n", (after_script - 1) / s,
                  after_script - 1, fw, fh, s, reinterpret_cast<const char*>(glGetString(GL_RENDERER)));
      const double n = after_script - 1;
      std::printf("lcnp-studio: per frame: ui %.2f ms, draw submit %.2f ms, swap %.2f ms\n", ms_ui / n, ms_draw / n,
                  ms_swap / n);
    }
    if (persist) studio->saveSettingsNow();
  }
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window);
  glfwTerminate();
  return code;
}
