// Car scene load/save with validation (docs/car.md).
#include "core/car/car_scene.h"

#include "core/scene/json_read.h"
#include "core/scene/scene_read.h"
#include "core/scene/scene_io.h"
#include "core/util/files.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

namespace lcnp {

namespace fs = std::filesystem;
using nlohmann::json;
using jsonread::child;
using jsonread::Reader;

namespace {

constexpr const char* kFormat = "lcnp-car-scene/1";

// A bare library name ("parallel-park" or "parallel-park.json"; no folders): the name without
// ".json", or empty.
std::string libraryName(const std::string& arg) {
  if (arg.empty() || arg.find('/') != std::string::npos || arg.find("..") != std::string::npos) return "";
  std::string name = arg;
  if (name.size() > 5 && name.compare(name.size() - 5, 5, ".json") == 0) name.resize(name.size() - 5);
  return name;
}

// Car-scene obstacles: the shared reader (walls 0.2 m thick unless given), and a valid polygon.
Obstacle readCarObstacle(const Reader& r, const json& j, const std::string& path, size_t index) {
  Obstacle o = jsonread::readObstacle(r, j, path, index, true, 0.2);
  if (auto prob = polygonProblem(o.polygon)) r.fail(child(path, o.wall ? "wall" : "polygon"), *prob);
  return o;
}

CarParams readCar(const Reader& r, const json& j, const std::string& path) {
  r.object(j, path, {"length", "width", "wheelbase", "rear_overhang", "v_max", "phi_max_deg"}, true);
  CarParams c;
  c.length = r.positive(r.require(j, path, "length"), child(path, "length"));
  c.width = r.positive(r.require(j, path, "width"), child(path, "width"));
  c.wheelbase = r.positive(r.require(j, path, "wheelbase"), child(path, "wheelbase"));
  c.rear_overhang = 0.5 * (c.length - c.wheelbase);
  if (const json* v = r.optional(j, "rear_overhang")) c.rear_overhang = r.nonNegative(*v, child(path, "rear_overhang"));
  if (const json* v = r.optional(j, "v_max")) c.v_max = r.positive(*v, child(path, "v_max"));
  const double phi = r.positive(r.require(j, path, "phi_max_deg"), child(path, "phi_max_deg"));
  if (phi >= 80.0) r.fail(child(path, "phi_max_deg"), "the steering limit must be below 80 degrees");
  c.phi_max = degToRad(phi);
  if (c.wheelbase + c.rear_overhang > c.length + 1e-12)
    r.fail(child(path, "wheelbase"), "wheelbase + rear_overhang must not exceed the length");
  if (c.length > 1e3 || c.width > 1e3) r.fail(path, "the car is implausibly large (more than 1 km)");
  return c;
}

std::string poseProblem(const CarScene& s, const CarCollider& col, const Pose2& q) {
  if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.theta)) return "the pose must be finite";
  Polygon placed = transformed(col.body(), q);
  for (Vec2 v : placed.outer)
    if (!s.workspace.contains(v)) return "the car leaves the workspace";
  for (const Obstacle& o : s.obstacles)
    if (polygonsOverlap(placed, o.polygon)) return "the car overlaps obstacle \"" + o.id + "\"";
  return "";
}

} // namespace

bool GoalTolerance::contains(const Pose2& goal, const Pose2& q) const {
  return std::hypot(q.x - goal.x, q.y - goal.y) <= position && std::abs(wrapPi(q.theta - goal.theta)) <= theta;
}

std::vector<Polygon> CarScene::obstaclePolygons() const { return lcnp::obstaclePolygons(obstacles); }

CarScene parseCarScene(const json& j, const std::string& file) {
  Reader r{file, nullptr};
  r.object(j, "", {"format", "name", "description", "workspace", "car", "obstacles", "start", "goal", "tolerance"}, true);
  const std::string fmt = r.string(r.require(j, "", "format"), "/format");
  if (fmt != kFormat) r.fail("/format", "expected \"" + std::string(kFormat) + "\", got \"" + fmt + "\"");
  CarScene s;
  s.source_file = file;
  s.name = r.id(r.require(j, "", "name"), "/name");
  if (const json* d = r.optional(j, "description")) s.description = r.string(*d, "/description");
  const json& ws = r.array(r.require(j, "", "workspace"), "/workspace");
  if (ws.size() != 4) r.fail("/workspace", "expected [xmin, ymin, xmax, ymax]");
  double w[4];
  for (size_t i = 0; i < 4; ++i) w[i] = r.number(ws[i], child("/workspace", i));
  if (!(w[2] > w[0] && w[3] > w[1])) r.fail("/workspace", "needs xmax > xmin and ymax > ymin");
  s.workspace = {w[0], w[1], w[2], w[3]};
  s.car = readCar(r, r.require(j, "", "car"), "/car");
  if (const json* obs = r.optional(j, "obstacles")) {
    r.array(*obs, "/obstacles");
    for (size_t i = 0; i < obs->size(); ++i) s.obstacles.push_back(readCarObstacle(r, (*obs)[i], child("/obstacles", i), i));
  }
  s.start = jsonread::readPose(r, r.require(j, "", "start"), "/start", true);
  s.goal = jsonread::readPose(r, r.require(j, "", "goal"), "/goal", true);
  if (const json* t = r.optional(j, "tolerance")) {
    r.object(*t, "/tolerance", {"position", "theta_deg"}, true);
    if (const json* p = r.optional(*t, "position")) s.tolerance.position = r.positive(*p, "/tolerance/position");
    if (const json* a = r.optional(*t, "theta_deg")) {
      double d = r.positive(*a, "/tolerance/theta_deg");
      if (d > 180) r.fail("/tolerance/theta_deg", "must be at most 180 degrees");
      s.tolerance.theta = degToRad(d);
    }
  }
  CarCollider col(s.car, s.obstaclePolygons(), s.workspace);
  for (const char* which : {"start", "goal"}) {
    const Pose2& q = std::string(which) == "start" ? s.start : s.goal;
    std::string why = poseProblem(s, col, q);
    if (!why.empty()) r.fail(std::string("/") + which, "at the " + std::string(which) + " pose " + why);
  }
  return s;
}

CarScene parseCarSceneText(const std::string& text, const std::string& file) {
  return parseCarScene(jsonread::parseText(text, file), file);
}

CarScene loadCarScene(const std::string& path) { return parseCarSceneText(jsonread::readBounded(path), path); }

json carSceneToJson(const CarScene& s) {
  auto pose = [](const Pose2& p) { return json{{"x", p.x}, {"y", p.y}, {"theta_deg", radToDeg(p.theta)}}; };
  json obs = json::array();
  for (const Obstacle& o : s.obstacles) {
    json e = {{"id", o.id}};
    if (o.wall)
      e["wall"] = {{"from", {o.wall->from.x, o.wall->from.y}}, {"to", {o.wall->to.x, o.wall->to.y}},
                   {"thickness", o.wall->thickness}};
    else
      e["polygon"] = polygonToJson(o.polygon);
    obs.push_back(e);
  }
  json j = {{"format", kFormat},
            {"name", s.name},
            {"workspace", {s.workspace.xmin, s.workspace.ymin, s.workspace.xmax, s.workspace.ymax}},
            {"car",
             {{"length", s.car.length},
              {"width", s.car.width},
              {"wheelbase", s.car.wheelbase},
              {"rear_overhang", s.car.rear_overhang},
              {"v_max", s.car.v_max},
              {"phi_max_deg", radToDeg(s.car.phi_max)}}},
            {"obstacles", obs},
            {"start", pose(s.start)},
            {"goal", pose(s.goal)},
            {"tolerance", {{"position", s.tolerance.position}, {"theta_deg", radToDeg(s.tolerance.theta)}}}};
  if (!s.description.empty()) j["description"] = s.description;
  return j;
}

void saveCarScene(const CarScene& s, const std::string& path) { writeFileAtomic(path, carSceneToJson(s).dump(2) + "\n"); }

std::vector<std::string> listCarScenes() {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(assetDir() + "/car", ec))
    if (e.is_regular_file() && e.path().extension() == ".json") out.push_back(e.path().stem().string());
  std::sort(out.begin(), out.end());
  return out;
}

std::string resolveCarScenePath(const std::string& arg) {
  std::error_code ec;
  if (fs::is_regular_file(arg, ec)) return arg;
  if (const std::string name = libraryName(arg); !name.empty()) {
    std::string lib = carLibraryPath(name);
    if (fs::is_regular_file(lib, ec)) return lib;
  }
  throw InputError(arg, "", unknownSceneReason(arg));
}

bool isCarSceneJson(const nlohmann::json& j) {
  if (!j.is_object()) return false;
  const auto f = j.find("format");
  return f != j.end() && f->is_string() && *f == kFormat;
}

std::string carLibraryPath(const std::string& name) { return assetDir() + "/car/" + name + ".json"; }

bool isCarSceneRef(const std::string& arg) {
  std::error_code ec;
  if (fs::is_regular_file(arg, ec)) {
    try {
      const nlohmann::json j = jsonread::parseFile(arg);
      return isCarSceneJson(j);
    } catch (const InputError&) {
      return false;  // the scene loader then says what is wrong with it
    }
  }
  const std::string name = libraryName(arg);
  if (name.empty() || fs::is_regular_file(assetDir() + "/environments/" + name + ".json", ec)) return false;
  return fs::is_regular_file(carLibraryPath(name), ec);
}

} // namespace lcnp
