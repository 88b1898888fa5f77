// `lcnp cspace` and `lcnp tasks` run as real processes: bad scenes exit 2 with their message, the JSON
// has its fields, PGM dumps and the slice PNG agree with the grid.
#include "core/util/files.h"
#include "tests/cli/cli_run.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <dlfcn.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

std::string writeScene(const std::string& name, const std::string& text) {
  std::string p = scratch() + "/" + name;
  std::ofstream(p) << text;
  return p;
}

json goodScene() {
  return json::parse(R"({
    "format": "lcnp-scene/1", "name": "cli", "workspace": [0, 0, 0.4572, 0.4572], "grid": [32, 32, 12],
    "obstacles": [
      {"id": "block", "polygon": {"outer": [[0.3, 0.3], [0.4, 0.3], [0.4, 0.4], [0.3, 0.4]], "holes": []}},
      {"id": "wall-1", "wall": {"from": [0.0, 0.2], "to": [0.2, 0.2], "thickness": 0.0254}}],
    "objects": [{"id": "peg", "shape": "rect-1x3"},
                {"id": "part", "polygon": {"outer": [[0, 0], [0.1, 0], [0.1, 0.025], [0, 0.025]], "holes": []}}],
    "tasks": [{"id": "move", "object": "peg", "start": {"x": 0.1, "y": 0.1, "theta_deg": 0},
               "goal": {"x": 0.2, "y": 0.3, "theta_deg": 90}}]})");
}

// A PNG reader for the test: chunks, zlib inflate through the system's libz (dlopen, so the test needs
// no extra link), and the five row filters. 8-bit RGB or RGBA only (what cv::imwrite writes).
struct Image {
  int width = 0, height = 0, channels = 0;
  std::vector<uint8_t> px;
  const uint8_t* at(int x, int y) const { return &px[(size_t(y) * width + x) * channels]; }
};

uint32_t be32(const std::string& s, size_t at) {
  return (uint32_t(uint8_t(s[at])) << 24) | (uint32_t(uint8_t(s[at + 1])) << 16) | (uint32_t(uint8_t(s[at + 2])) << 8) |
         uint32_t(uint8_t(s[at + 3]));
}

bool readPng(const std::string& path, Image& img, std::string& why) {
  std::string f = slurp(path);
  if (f.size() < 8 || f.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0) return why = "not a PNG", false;
  std::string idat;
  int depth = 0, colour = 0;
  for (size_t at = 8; at + 8 <= f.size();) {
    uint32_t len = be32(f, at);
    std::string type = f.substr(at + 4, 4);
    if (at + 12 + len > f.size()) return why = "truncated chunk", false;
    if (type == "IHDR") {
      img.width = int(be32(f, at + 8));
      img.height = int(be32(f, at + 12));
      depth = uint8_t(f[at + 16]);
      colour = uint8_t(f[at + 17]);
    } else if (type == "IDAT") {
      idat += f.substr(at + 8, len);
    } else if (type == "IEND") {
      break;
    }
    at += 12 + len;
  }
  if (depth != 8 || (colour != 2 && colour != 6)) return why = "unexpected PNG format", false;
  img.channels = colour == 2 ? 3 : 4;
  void* z = dlopen("libz.so.1", RTLD_NOW);
  if (!z) return why = "cannot load libz.so.1", false;
  using Uncompress = int (*)(unsigned char*, unsigned long*, const unsigned char*, unsigned long);
  auto uncompress = reinterpret_cast<Uncompress>(dlsym(z, "uncompress"));
  if (!uncompress) return why = "no uncompress in libz", false;
  const size_t stride = size_t(img.width) * img.channels;
  std::vector<uint8_t> raw((stride + 1) * img.height);
  unsigned long rawLen = raw.size();
  if (uncompress(raw.data(), &rawLen, reinterpret_cast<const unsigned char*>(idat.data()), idat.size()) != 0 ||
      rawLen != raw.size())
    return why = "inflate failed", false;
  img.px.assign(stride * img.height, 0);
  const int bpp = img.channels;
  for (int y = 0; y < img.height; ++y) {
    const uint8_t filter = raw[y * (stride + 1)];
    const uint8_t* src = &raw[y * (stride + 1) + 1];
    uint8_t* row = &img.px[y * stride];
    const uint8_t* up = y > 0 ? &img.px[(y - 1) * stride] : nullptr;
    for (size_t x = 0; x < stride; ++x) {
      int a = x >= size_t(bpp) ? row[x - bpp] : 0, b = up ? up[x] : 0, c = (up && x >= size_t(bpp)) ? up[x - bpp] : 0;
      int pred = 0;
      switch (filter) {
        case 0: pred = 0; break;
        case 1: pred = a; break;
        case 2: pred = b; break;
        case 3: pred = (a + b) / 2; break;
        case 4: {
          int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
          pred = (pa <= pb && pa <= pc) ? a : (pb <= pc ? b : c);
          break;
        }
        default: return why = "bad filter", false;
      }
      row[x] = uint8_t(src[x] + pred);
    }
  }
  return true;
}

struct Pgm {
  int w = 0, h = 0;
  std::string data;
};
Pgm readPgm(const std::string& path) {
  std::string f = slurp(path);
  std::istringstream in(f);
  std::string magic;
  int maxv = 0;
  Pgm p;
  in >> magic >> p.w >> p.h >> maxv;
  in.get();  // the single whitespace after the header
  EXPECT_EQ(magic, "P5") << path;
  EXPECT_EQ(maxv, 255) << path;
  p.data = f.substr(size_t(in.tellg()));
  return p;
}

} // namespace

// ---- bad input: exit code 2 and a message naming the file, the JSON path and the reason ----

struct BadCase {
  const char* name;
  std::string text;
  const char* path;
  const char* reason;
};

std::vector<BadCase> badCases() {
  std::vector<BadCase> cases;
  auto with = [](auto edit) {
    json j = goodScene();
    edit(j);
    return j.dump(1);
  };
  cases.push_back({"malformed", "{\n \"name\": \"x\",\n \"grid\": [1,, 2]\n}", "", "malformed JSON: parse error at line 3"});
  std::string inf = goodScene().dump(1);
  inf.replace(inf.find("0.4572"), 6, "1e999");
  cases.push_back({"inf", inf, "", "not a finite number"});
  cases.push_back({"nan-string", with([](json& j) { j["objects"][1]["polygon"]["outer"][2][0] = "NaN"; }),
                   "/objects/1/polygon/outer/2/0", "expected a number, got a string"});
  cases.push_back({"huge", with([](json& j) { j["obstacles"][0]["polygon"]["outer"][1][1] = 1e200; }),
                   "/obstacles/0/polygon/outer/1/1", "out of range"});
  cases.push_back({"self-intersecting",
                   with([](json& j) { j["obstacles"][0]["polygon"]["outer"] = json::parse("[[0.3,0.3],[0.4,0.4],[0.4,0.3],[0.3,0.4]]"); }),
                   "/obstacles/0/polygon/outer", "intersects itself"});
  cases.push_back({"two-vertices", with([](json& j) { j["objects"][1]["polygon"]["outer"] = json::parse("[[0,0],[0.1,0]]"); }),
                   "/objects/1/polygon/outer", "at least 3 vertices"});
  cases.push_back({"hole-outside",
                   with([](json& j) { j["obstacles"][0]["polygon"]["holes"] = json::parse("[[[0.1,0.1],[0.12,0.1],[0.12,0.12]]]"); }),
                   "/obstacles/0/polygon/holes/0", "outside the outer loop"});
  cases.push_back({"outside-workspace", with([](json& j) { j["tasks"][0]["goal"]["y"] = 0.45; }), "/tasks/0/goal",
                   "outside the workspace"});
  cases.push_back({"unknown-shape", with([](json& j) { j["objects"][0]["shape"] = "l-shap"; }), "/objects/0/shape",
                   "unknown shape id \"l-shap\""});
  cases.push_back({"wrong-type", with([](json& j) { j["tasks"] = json::object(); }), "/tasks", "expected an array"});
  cases.push_back({"unknown-key", with([](json& j) { j["colour"] = "red"; }), "/colour", "unknown key \"colour\""});
  cases.push_back({"unknown-object", with([](json& j) { j["tasks"][0]["object"] = "ghost"; }), "/tasks/0/object",
                   "unknown object \"ghost\""});
  cases.push_back({"duplicate-id", with([](json& j) { j["objects"][1]["id"] = "block"; }), "/objects/1/id",
                   "duplicate id \"block\""});
  cases.push_back({"zero-grid", with([](json& j) { j["grid"][0] = 0; }), "/grid/0", "must be positive"});
  cases.push_back({"zero-thickness", with([](json& j) { j["obstacles"][1]["wall"]["thickness"] = -0.01; }),
                   "/obstacles/1/wall/thickness", "must be positive"});
  return cases;
}

class CliBadScene : public ::testing::TestWithParam<BadCase> {};

TEST_P(CliBadScene, ExitsTwoWithFilePathAndReason) {
  const BadCase& c = GetParam();
  std::string file = writeScene(std::string(c.name) + ".json", c.text);
  for (const char* cmd : {"cspace", "tasks"}) {
    Result r = runLcnp(std::string(cmd) + " " + quote(file) + " --json");
    EXPECT_EQ(r.code, 2) << cmd << ": " << r.err;
    EXPECT_NE(r.err.find(file), std::string::npos) << cmd << ": " << r.err;
    if (*c.path) {
      EXPECT_NE(r.err.find(std::string("at ") + c.path + ":"), std::string::npos) << cmd << ": " << r.err;
    }
    EXPECT_NE(r.err.find(c.reason), std::string::npos) << cmd << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << cmd << ": " << r.out;
  }
}

INSTANTIATE_TEST_SUITE_P(EachClass, CliBadScene, ::testing::ValuesIn(badCases()),
                         [](const ::testing::TestParamInfo<BadCase>& info) {
                           std::string n = info.param.name;
                           for (char& ch : n)
                             if (ch == '-') ch = '_';
                           return n;
                         });

TEST(CliSceneErrors, BadArgumentsExitTwo) {
  Result r = runLcnp("cspace no-such-environment");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("peg-in-hole"), std::string::npos) << r.err;  // lists the library
  r = runLcnp("cspace peg-in-hole --grid 0x128x60");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--grid"), std::string::npos) << r.err;
  r = runLcnp("cspace peg-in-hole --grid 128x128");
  EXPECT_EQ(r.code, 2);
  r = runLcnp("cspace peg-in-hole --object ghost");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("ghost"), std::string::npos) << r.err;
  r = runLcnp("cspace peg-in-hole --slice-png ninety " + quote(scratch() + "/x.png"));
  EXPECT_EQ(r.code, 2);
  r = runLcnp("tasks");
  EXPECT_EQ(r.code, 2);
  r = runLcnp("cspace peg-in-hole --grid 16x16x4 --slice-png 0 /nonexistent-dir/x.png");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--slice-png"), std::string::npos) << r.err;
}

// ---- cspace output ----

TEST(CliCspace, JsonHasEveryFieldWithItsType) {
  Result r = runLcnp("cspace peg-in-hole --json");
  ASSERT_EQ(r.code, 0) << r.err;
  json j = json::parse(r.out);
  ASSERT_TRUE(j["grid"].is_array());
  ASSERT_EQ(j["grid"].size(), 3u);
  EXPECT_EQ(j["grid"], json::array({128, 128, 60}));
  EXPECT_TRUE(j["occupied"].is_number_unsigned());
  EXPECT_GT(j["occupied"].get<size_t>(), 0u);
  EXPECT_LT(j["occupied"].get<size_t>(), 128u * 128 * 60);
  EXPECT_TRUE(j["build_ms"].is_number());
  EXPECT_GE(j["build_ms"].get<double>(), 0);
  EXPECT_TRUE(j["facets"].is_number_unsigned());
  EXPECT_GT(j["facets"].get<size_t>(), 0u);
  EXPECT_TRUE(j["missed_facets"].is_number_unsigned());
  ASSERT_TRUE(j["workspace"].is_array());
  EXPECT_NEAR(j["workspace"][2].get<double>(), 0.4572, 1e-9);
  EXPECT_EQ(j["object_id"], "peg");
  // The object's loops in its own frame, centroid at the origin: the 1 x 3 in peg.
  const json& outer = j["object"]["outer"];
  ASSERT_EQ(outer.size(), 4u);
  double sx = 0, sy = 0, xmax = -1;
  for (const json& p : outer) {
    ASSERT_TRUE(p.is_array() && p.size() == 2 && p[0].is_number());
    sx += p[0].get<double>();
    sy += p[1].get<double>();
    xmax = std::max(xmax, p[0].get<double>());
  }
  EXPECT_NEAR(sx, 0, 1e-9);
  EXPECT_NEAR(sy, 0, 1e-9);
  EXPECT_NEAR(xmax, 1.5 * 0.0254, 1e-9);
  EXPECT_TRUE(j["object"]["holes"].is_array());
  ASSERT_TRUE(j["obstacles"].is_array());
  EXPECT_GE(j["obstacles"].size(), 5u);
  for (const json& o : j["obstacles"]) {
    EXPECT_TRUE(o["outer"].is_array());
    EXPECT_TRUE(o["holes"].is_array());
  }
}

TEST(CliCspace, TextOutputAndOptions) {
  Result r = runLcnp("cspace wall-sequence --object peg --grid 48x40x12");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("48 x 40 x 12"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("peg"), std::string::npos) << r.out;
  r = runLcnp("cspace wall-sequence --object peg --grid 48x40x12 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["grid"], json::array({48, 40, 12}));
  EXPECT_EQ(json::parse(r.out)["object_id"], "peg");
  r = runLcnp("cspace --help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("--slice-png"), std::string::npos);
}

TEST(CliCspace, DumpPgmWritesEverySliceWithHighYInTheTopRows) {
  const std::string dir = scratch() + "/pgm/new";  // created by the command
  fs::remove_all(scratch() + "/pgm");
  Result r = runLcnp("cspace peg-in-hole --grid 64x64x12 --json --dump-pgm " + quote(dir));
  ASSERT_EQ(r.code, 0) << r.err;
  json j = json::parse(r.out);
  const int nx = 64, ny = 64, nt = 12;
  size_t files = 0;
  for (auto& e : fs::directory_iterator(dir)) files += e.path().extension() == ".pgm";
  EXPECT_EQ(files, size_t(nt));
  size_t occupied = 0;
  std::vector<Pgm> slices;
  for (int k = 0; k < nt; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "/slice_%03d.pgm", k);
    Pgm p = readPgm(dir + name);
    ASSERT_EQ(p.w, nx);
    ASSERT_EQ(p.h, ny);
    ASSERT_EQ(p.data.size(), size_t(nx * ny));
    for (char c : p.data) {
      ASSERT_TRUE(uint8_t(c) == 0 || uint8_t(c) == 255);
      occupied += uint8_t(c) == 255;
    }
    slices.push_back(p);
  }
  EXPECT_EQ(occupied, j["occupied"].get<size_t>());
  const double x0 = j["workspace"][0], y0 = j["workspace"][1], x1 = j["workspace"][2], y1 = j["workspace"][3];
  auto at = [&](const Pgm& p, double x, double y) {
    int i = int((x - x0) / (x1 - x0) * nx), jj = int((y - y0) / (y1 - y0) * ny);
    return uint8_t(p.data[size_t(ny - 1 - jj) * nx + i]);  // row 0 = highest y
  };
  // A point inside an obstacle is occupied in every slice (the reference point itself collides).
  for (const json& o : j["obstacles"]) {
    double cx = 0, cy = 0;
    for (const json& v : o["outer"]) {
      cx += v[0].get<double>();
      cy += v[1].get<double>();
    }
    cx /= o["outer"].size();
    cy /= o["outer"].size();
    for (int k = 0; k < nt; ++k) EXPECT_EQ(at(slices[k], cx, cy), 255) << "obstacle at " << cx << "," << cy << " k " << k;
  }
  // The first task's start (low y, θ = 0) is free; the same column high up is inside the left block.
  Result t = runLcnp("tasks peg-in-hole --json");
  ASSERT_EQ(t.code, 0) << t.err;
  json start = json::parse(t.out)["tasks"][0]["start"];
  EXPECT_EQ(at(slices[0], start["x"], start["y"]), 0);
  EXPECT_EQ(at(slices[0], start["x"], y1 - (start["y"].get<double>() - y0)), 255);
}

TEST(CliCspace, SlicePngShowsTheOccupiedColourWhereCellsAreOccupied) {
  const std::string dir = scratch() + "/png";
  fs::create_directories(dir);
  const std::string png = dir + "/slice.png";
  Result r = runLcnp("cspace peg-in-hole --grid 64x64x12 --json --slice-png 91 " + quote(png) + " --dump-pgm " + quote(dir));
  ASSERT_EQ(r.code, 0) << r.err;
  json info = json::parse(r.out)["slice_png"];
  EXPECT_EQ(info["k"], 3);  // nearest slice to 91° with 30° slices
  EXPECT_NEAR(info["theta_deg"].get<double>(), 90.0, 1e-9);
  EXPECT_GT(info["boundary_segments"].get<size_t>(), 0u);
  Image img;
  std::string why;
  ASSERT_TRUE(readPng(png, img, why)) << why;
  EXPECT_EQ(img.width, info["width"].get<int>());
  EXPECT_EQ(img.height, info["height"].get<int>());
  Pgm slice = readPgm(dir + "/slice_003.pgm");
  const int left = info["left"], top = info["top"], cp = info["cell_px"];
  const json occ = info["colours"]["occupied"], freeC = info["colours"]["free"];
  int occShown = 0, occCells = 0, freeShown = 0, freeCells = 0;
  for (int row = 0; row < slice.h; ++row)
    for (int i = 0; i < slice.w; ++i) {
      const uint8_t* p = img.at(left + i * cp + cp / 2, top + row * cp + cp / 2);  // RGB
      bool looksOcc = p[0] == occ[0] && p[1] == occ[1] && p[2] == occ[2];
      bool looksFree = p[0] == freeC[0] && p[1] == freeC[1] && p[2] == freeC[2];
      if (uint8_t(slice.data[size_t(row) * slice.w + i]) == 255) {
        ++occCells;
        occShown += looksOcc;
        EXPECT_FALSE(looksFree) << i << "," << row;
      } else {
        ++freeCells;
        freeShown += looksFree;
        EXPECT_FALSE(looksOcc) << i << "," << row;
      }
    }
  ASSERT_GT(occCells, 0);
  ASSERT_GT(freeCells, 0);
  EXPECT_GT(occShown, occCells / 3);  // the rest lie under the drawn obstacles or boundary lines
  EXPECT_GT(freeShown, freeCells * 8 / 10);
}

// ---- tasks ----

TEST(CliTasks, ListsTasksWithDegreesAndFreePoses) {
  Result r = runLcnp("tasks peg-in-hole --json");
  ASSERT_EQ(r.code, 0) << r.err;
  json j = json::parse(r.out);
  ASSERT_TRUE(j["tasks"].is_array());
  ASSERT_GE(j["tasks"].size(), 1u);
  const json& t = j["tasks"][0];
  EXPECT_EQ(t["id"], "insert");
  EXPECT_EQ(t["object"], "peg");
  EXPECT_NEAR(t["goal"]["theta_deg"].get<double>(), 90, 1e-9);
  EXPECT_TRUE(t["tolerance"]["position"].is_number());
  EXPECT_TRUE(t["tolerance"]["theta_deg"].is_number());
  for (const json& task : j["tasks"]) {
    EXPECT_TRUE(task["start_hits"].empty()) << task.dump();
    EXPECT_TRUE(task["goal_hits"].empty()) << task.dump();
  }
  r = runLcnp("tasks open-table");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("l-rotate"), std::string::npos) << r.out;
  // A task whose start overlaps an obstacle is listed with the obstacle it hits.
  json bad = goodScene();
  bad["tasks"][0]["start"] = {{"x", 0.35}, {"y", 0.35}, {"theta_deg", 0}};
  std::string file = writeScene("hits.json", bad.dump());
  r = runLcnp("tasks " + quote(file) + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["tasks"][0]["start_hits"], json::array({"block"}));
}

TEST(CliTasks, CheckSaysFreeConnectedPerTaskAndExits2WhenOneIsNot) {
  Result r = runLcnp("tasks peg-in-hole --check --json");
  ASSERT_EQ(r.code, 0) << r.err;
  json j = json::parse(r.out);
  ASSERT_FALSE(j["tasks"].empty());
  for (const json& t : j["tasks"]) {
    EXPECT_TRUE(t["check"]["ok"].get<bool>()) << t.dump();
    EXPECT_EQ(t["check"]["verdict"], "free, connected") << t.dump();
    EXPECT_FALSE(t["label"].get<std::string>().empty()) << "library tasks are labelled: " << t.dump();
  }
  EXPECT_EQ(j["check"]["failed"], 0);
  EXPECT_EQ(j["check"]["tasks"], j["tasks"].size());
  EXPECT_TRUE(j["per_label"].contains("peg-in-hole")) << j["per_label"].dump();
  // A start on the block: listed, the reason given, exit 2.
  json bad = goodScene();
  bad["tasks"][0]["start"] = {{"x", 0.35}, {"y", 0.35}, {"theta_deg", 0}};
  std::string file = writeScene("check-hits.json", bad.dump());
  r = runLcnp("tasks " + quote(file) + " --check");
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_NE(r.out.find("start overlaps block"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1 not free and connected"), std::string::npos) << r.out;
  // A bad label is refused on load with its JSON path.
  bad = goodScene();
  bad["tasks"][0]["label"] = "tricky";
  r = runLcnp("tasks " + quote(writeScene("bad-label.json", bad.dump())));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("/tasks/0/label"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("unknown task label \"tricky\""), std::string::npos) << r.err;
}
