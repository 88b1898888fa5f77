#pragma once
// Shared by the studio's GUI tests: run lcnp-studio (under xvfb-run), write scripts, read screenshots
// and their geometry sidecars, map world points to pixels.
#include "core/geom/polygon.h"
#include "core/view/palette.h"

#include <nlohmann/json.hpp>
#include <stb_image.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

namespace uitest {
using namespace lcnp;
namespace fs = std::filesystem;


inline const std::string kStudio = LCNP_STUDIO;
inline const std::string kScene = std::string(LCNP_TEST_ASSETS) + "/environments/peg-in-hole.json";

inline fs::path outDir() {
  fs::path d = fs::path(LCNP_BINARY_DIR) / "tests" / "ui-shots";
  fs::create_directories(d);
  return d;
}

inline bool haveXvfb() { return std::system("command -v xvfb-run > /dev/null 2>&1") == 0; }

struct RunResult {
  int code = -1;
  std::string out;  // stdout and stderr
};

inline RunResult run(const std::string& args, bool xvfb = true, const std::string& env = "") {
  std::string cmd = env + (xvfb ? " xvfb-run -a -s \"-screen 0 1280x800x24\" " : " ") + kStudio + " " + args + " 2>&1";
  RunResult r;
  // xvfb-run itself sometimes fails to remove its temporary directory (exit 5) after the studio has
  // finished, which hides the studio's own exit code: that run is made once more
  for (int attempt = 0; attempt < 2; ++attempt) {
    r = RunResult{};
    FILE* p = popen(cmd.c_str(), "r");
    if (!p) return r;
    char buf[4096];
    while (size_t n = fread(buf, 1, sizeof buf, p)) r.out.append(buf, n);
    int st = pclose(p);
    r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    if (!(xvfb && r.code == 5 && r.out.find("problem while cleaning up temporary directory") != std::string::npos)) break;
  }
  return r;
}

inline std::string writeScript(const std::string& name, const nlohmann::json& j) {
  fs::path p = outDir() / name;
  std::ofstream(p) << j.dump(1);
  return p.string();
}

struct Image {
  int w = 0, h = 0;
  std::shared_ptr<unsigned char> px;
  std::array<int, 3> at(double x, double y) const {
    int i = int(std::floor(x)), j = int(std::floor(y));
    if (i < 0 || j < 0 || i >= w || j >= h) return {-1, -1, -1};
    const unsigned char* p = px.get() + (size_t(j) * w + i) * 3;
    return {p[0], p[1], p[2]};
  }
};

inline Image loadPng(const std::string& file) {
  Image im;
  int n = 0;
  unsigned char* d = stbi_load(file.c_str(), &im.w, &im.h, &n, 3);
  if (d) im.px.reset(d, [](unsigned char* q) { stbi_image_free(q); });
  return im;
}

inline nlohmann::json loadJson(const std::string& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in, nullptr, false);
}

inline bool near(std::array<int, 3> p, Rgba c, int tol) {
  const int r = int(c.r * 255 + 0.5f), g = int(c.g * 255 + 0.5f), b = int(c.b * 255 + 0.5f);
  return std::abs(p[0] - r) <= tol && std::abs(p[1] - g) <= tol && std::abs(p[2] - b) <= tol;
}

// world → pixel of a 2-D view from the screenshot's geometry sidecar
struct ViewMap {
  double ox, oy, sx, sy, scale, cx, cy;
  explicit ViewMap(const nlohmann::json& v)
      : ox(v["origin"][0]), oy(v["origin"][1]), sx(v["size"][0]), sy(v["size"][1]), scale(v["scale"]),
        cx(v["centre"][0]), cy(v["centre"][1]) {}
  double px(double x) const { return ox + sx / 2 + (x - cx) * scale; }
  double py(double y) const { return oy + sy / 2 - (y - cy) * scale; }
};

inline double boundaryDistance(const Polygon& p, Vec2 q) {
  double d = 1e9;
  auto loop = [&](const Loop& l) {
    for (size_t i = 0; i < l.size(); ++i) d = std::min(d, pointSegmentDistance(q, l[i], l[(i + 1) % l.size()]));
  };
  loop(p.outer);
  for (const Loop& h : p.holes) loop(h);
  return d;
}

// fraction of interior sample points (clear of the outline) showing the colour
inline double interiorMatch(const Image& im, const ViewMap& m, const Polygon& poly, Rgba c, int tol, int* samples) {
  Box2 b = bounds(poly);
  int n = 0, ok = 0;
  const double step = 3.0 / m.scale, margin = 4.0 / m.scale;
  for (double x = b.xmin; x <= b.xmax; x += step)
    for (double y = b.ymin; y <= b.ymax; y += step) {
      if (!pointInPolygon(poly, {x, y}) || boundaryDistance(poly, {x, y}) < margin) continue;
      ++n;
      ok += near(im.at(m.px(x), m.py(y)), c, tol);
    }
  if (samples) *samples = n;
  return n ? double(ok) / n : 0.0;
}

} // namespace uitest
