// Scene JSON: parsing, defaults, normalization, round trips and one test per class of bad input.
#include "core/scene/scene_io.h"
#include "core/util/error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>

using namespace lcnp;
using nlohmann::json;

namespace {

// A small valid scene; tests break one thing at a time.
json baseScene() {
  return json::parse(R"({
    "format": "lcnp-scene/1", "name": "unit", "workspace": [0, 0, 0.4572, 0.4572], "grid": [64, 64, 36],
    "obstacles": [
      {"id": "block", "polygon": {"outer": [[0.3, 0.3], [0.4, 0.3], [0.4, 0.4], [0.3, 0.4]], "holes": []}},
      {"id": "wall-1", "wall": {"from": [0.0, 0.2], "to": [0.2, 0.2], "thickness": 0.0254}}],
    "objects": [
      {"id": "peg", "shape": "rect-1x3"},
      {"id": "part", "polygon": {"outer": [[0, 0], [0.1, 0], [0.1, 0.025], [0, 0.025]], "holes": []}}],
    "tasks": [
      {"id": "move", "object": "peg", "start": {"x": 0.1, "y": 0.1, "theta_deg": 0},
       "goal": {"x": 0.2, "y": 0.3, "theta_deg": 90}, "tolerance": {"position": 0.005, "theta_deg": 6}}],
    "errors": {"push_direction_deg": 10, "position": 0.01, "theta_deg": 10}})");
}

// Parses and expects an InputError; returns it for the assertions on its parts.
InputError expectError(const std::string& text) {
  try {
    parseSceneText(text, "bad.json");
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError for:\n" << text;
  return InputError("", "", "");
}
InputError expectError(const json& j) { return expectError(j.dump()); }
InputError expectError(const char* text) { return expectError(std::string(text)); }

void expectMessage(const InputError& e, const std::string& path, const std::string& reasonPart) {
  EXPECT_EQ(e.file, "bad.json");
  EXPECT_EQ(e.json_path, path) << e.what();
  EXPECT_NE(e.reason.find(reasonPart), std::string::npos) << e.what();
  std::string what = e.what();
  EXPECT_NE(what.find("bad.json"), std::string::npos) << what;
  if (!path.empty()) {
    EXPECT_NE(what.find(path), std::string::npos) << what;
  }
}

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("lcnp-scene-" + std::to_string(::getpid()) + "-" + name)).string();
}

} // namespace

TEST(SceneIO, ParsesEveryKeyAndConvertsUnits) {
  Scene s = parseScene(baseScene(), "unit.json");
  EXPECT_EQ(s.name, "unit");
  EXPECT_EQ(s.grid.nx, 64);
  EXPECT_EQ(s.grid.nt, 36);
  ASSERT_EQ(s.obstacles.size(), 2u);
  ASSERT_EQ(s.objects.size(), 2u);
  ASSERT_EQ(s.tasks.size(), 1u);
  EXPECT_EQ(s.objects[0].shape, "rect-1x3");
  EXPECT_NEAR(s.tasks[0].goal.theta, kPi / 2, 1e-12);
  EXPECT_NEAR(s.tasks[0].tolerance.theta, degToRad(6), 1e-12);
  EXPECT_NEAR(s.errors.push_direction, degToRad(10), 1e-12);
  EXPECT_EQ(s.source_file, "unit.json");
  EXPECT_TRUE(s.warnings.empty());
}

TEST(SceneIO, GridErrorsAndToleranceDefaultToThesisValues) {
  json j = baseScene();
  j.erase("grid");
  j.erase("errors");
  j["tasks"][0].erase("tolerance");
  Scene s = parseScene(j, "unit.json");
  EXPECT_EQ(s.grid.nx, 128);
  EXPECT_EQ(s.grid.ny, 128);
  EXPECT_EQ(s.grid.nt, 60);
  EXPECT_NEAR(s.errors.push_direction, degToRad(10), 1e-12);
  EXPECT_NEAR(s.errors.position, 0.01, 1e-12);
  EXPECT_NEAR(s.errors.theta, degToRad(10), 1e-12);
  EXPECT_NEAR(s.tasks[0].tolerance.position, 0.005, 1e-12);
}

TEST(SceneIO, NormalizesLoopOrientation) {
  json j = baseScene();
  // Clockwise outer, counter-clockwise hole: both must be flipped.
  j["obstacles"][0]["polygon"] = json::parse(
      R"({"outer": [[0.3, 0.3], [0.3, 0.4], [0.4, 0.4], [0.4, 0.3]], "holes": [[[0.32, 0.32], [0.38, 0.32], [0.38, 0.38], [0.32, 0.38]]]})");
  Scene s = parseScene(j, "unit.json");
  EXPECT_GT(signedArea(s.obstacles[0].polygon.outer), 0);
  ASSERT_EQ(s.obstacles[0].polygon.holes.size(), 1u);
  EXPECT_LT(signedArea(s.obstacles[0].polygon.holes[0]), 0);
  // The wall rectangle comes out counter-clockwise too.
  EXPECT_GT(signedArea(s.obstacles[1].polygon.outer), 0);
}

TEST(SceneIO, RecentresObjectsOnTheirAreaCentroid) {
  json j = baseScene();
  // An L given far from the origin, clockwise.
  j["objects"][1]["polygon"] = json::parse(
      R"({"outer": [[1, 1], [1, 1.05], [1.025, 1.05], [1.025, 1.025], [1.075, 1.025], [1.075, 1]]})");
  Scene s = parseScene(j, "unit.json");
  const Object& o = s.objects[1];
  Vec2 c = areaCentroid(o.polygon);
  EXPECT_NEAR(c.x, 0, 1e-12);
  EXPECT_NEAR(c.y, 0, 1e-12);
  // L of legs 3 and 2 units (0.025): centroid (1.25, 0.75) units from the corner.
  EXPECT_NEAR(o.file_offset.x, 1 + 0.03125, 1e-12);
  EXPECT_NEAR(o.file_offset.y, 1 + 0.01875, 1e-12);
  // Library shapes are re-centred as well.
  Vec2 c0 = areaCentroid(s.objects[0].polygon);
  EXPECT_NEAR(c0.x, 0, 1e-12);
  EXPECT_NEAR(c0.y, 0, 1e-12);
  // Saving writes the polygon back where the file had it.
  json out = sceneToJson(s);
  const json& outer = out["objects"][1]["polygon"]["outer"];
  bool found = false;
  for (const json& p : outer) found |= std::abs(p[0].get<double>() - 1.075) < 1e-12 && std::abs(p[1].get<double>() - 1) < 1e-12;
  EXPECT_TRUE(found) << outer.dump();
}

TEST(SceneIO, WallIsTheThickSegmentRectangle) {
  Scene s = parseScene(baseScene(), "unit.json");
  const Obstacle& w = s.obstacles[1];
  ASSERT_TRUE(w.wall.has_value());
  Box2 b = bounds(w.polygon);
  EXPECT_NEAR(b.xmin, 0.0, 1e-12);
  EXPECT_NEAR(b.xmax, 0.2, 1e-12);
  EXPECT_NEAR(b.ymin, 0.2 - 0.0127, 1e-12);
  EXPECT_NEAR(b.ymax, 0.2 + 0.0127, 1e-12);
  EXPECT_NEAR(area(w.polygon), 0.2 * 0.0254, 1e-12);
}

TEST(SceneIO, AClosedRingIsTheSameLoop) {
  json j = baseScene();
  j["obstacles"][0]["polygon"]["outer"].push_back({0.3, 0.3});
  Scene s = parseScene(j, "unit.json");
  EXPECT_EQ(s.obstacles[0].polygon.outer.size(), 4u);
}

TEST(SceneIO, SaveLoadRoundTripIsEqual) {
  json j = baseScene();
  j["objects"][1]["support"] = json::parse(R"({"kind": "points", "points": [[0.01, 0.01], [0.09, 0.01], [0.05, 0.02]], "weights": [1, 2, 1]})");
  j["objects"][1]["mu_contact"] = 0.3;
  Scene a = parseScene(j, "unit.json");
  std::string path = tempPath("rt.json");
  saveScene(a, path);
  Scene b = loadScene(path);
  std::filesystem::remove(path);
  ASSERT_EQ(b.objects.size(), a.objects.size());
  const Object& oa = a.objects[1];
  const Object& ob = b.objects[1];
  ASSERT_TRUE(ob.support.has_value());
  ASSERT_EQ(ob.support->points.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(ob.support->points[i].x, oa.support->points[i].x, 1e-12);
    EXPECT_NEAR(ob.support->points[i].y, oa.support->points[i].y, 1e-12);
  }
  EXPECT_EQ(ob.support->weights, oa.support->weights);
  EXPECT_EQ(ob.mu_contact, oa.mu_contact);
  EXPECT_EQ(sceneToJson(b).dump(), sceneToJson(a).dump());
}

TEST(SceneIO, CameraIsKeptVerbatim) {
  json j = baseScene();
  json cam = json::parse(R"({"model": "pinhole", "K": [[800, 0, 320], [0, 800, 240], [0, 0, 1]], "dist": [0.1, -0.02, 0, 0, 0],
                             "table_from_image": {"h": [1, 0, 0, 0, 1, 0, 0, 0, 1]}, "note": "from below"})");
  j["camera"] = cam;
  Scene s = parseScene(j, "unit.json");
  EXPECT_EQ(json::parse(s.camera_json), cam);
  EXPECT_EQ(sceneToJson(s)["camera"], cam);
  j.erase("camera");
  EXPECT_TRUE(parseScene(j, "unit.json").camera_json.empty());
  EXPECT_FALSE(sceneToJson(parseScene(j, "unit.json")).contains("camera"));
}

TEST(SceneIO, UnknownNestedKeysAreWarnings) {
  json j = baseScene();
  j["obstacles"][0]["colour"] = "red";
  Scene s = parseScene(j, "unit.json");
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_NE(s.warnings[0].find("/obstacles/0/colour"), std::string::npos) << s.warnings[0];
}

TEST(SceneIO, ValidateSceneChecksInMemoryEdits) {
  Scene s = parseScene(baseScene(), "unit.json");
  validateScene(s);
  s.tasks[0].goal.x = 0.45;  // the peg's end now sticks out of the table
  try {
    validateScene(s);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.json_path, "/tasks/0/goal");
    EXPECT_NE(e.reason.find("outside the workspace"), std::string::npos) << e.what();
  }
}

TEST(SceneIO, ResolvesLibraryNamesAndPaths) {
  std::string p = resolveScenePath("peg-in-hole");
  EXPECT_TRUE(std::filesystem::is_regular_file(p)) << p;
  EXPECT_EQ(resolveScenePath(p), p);
  EXPECT_EQ(resolveScenePath("peg-in-hole.json"), p);
  try {
    resolveScenePath("no-such-env");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(e.reason.find("peg-in-hole"), std::string::npos) << e.what();  // lists the library
  }
}

// ---- one test per class of bad input: the message names the file, the JSON path and the reason ----

TEST(SceneErrors, MalformedJsonGivesLineAndColumn) {
  InputError e = expectError("{\n  \"name\": \"x\",\n  \"grid\": [1, 2,, 3]\n}");
  expectMessage(e, "", "malformed JSON");
  EXPECT_NE(e.reason.find("line 3"), std::string::npos) << e.what();
  EXPECT_NE(e.reason.find("column"), std::string::npos) << e.what();
}

TEST(SceneErrors, OverflowingNumberIsNotFinite) {
  std::string text = baseScene().dump(1);
  text.replace(text.find("0.4572"), 6, "1e999");
  InputError e = expectError(text);
  expectMessage(e, "", "not a finite number");
  EXPECT_NE(e.reason.find("line "), std::string::npos) << e.what();
}

TEST(SceneErrors, HugeNumberIsOutOfRange) {
  json j = baseScene();
  j["obstacles"][0]["polygon"]["outer"][2][0] = 1e300;
  expectMessage(expectError(j), "/obstacles/0/polygon/outer/2/0", "out of range");
}

TEST(SceneErrors, StringWhereANumberBelongs) {
  json j = baseScene();
  j["objects"][1]["polygon"]["outer"][2][1] = "NaN";
  expectMessage(expectError(j), "/objects/1/polygon/outer/2/1", "expected a number, got a string (\"NaN\")");
}

TEST(SceneErrors, SelfIntersectingLoop) {
  json j = baseScene();
  j["obstacles"][0]["polygon"]["outer"] = json::parse("[[0.3, 0.3], [0.4, 0.4], [0.4, 0.3], [0.3, 0.4]]");
  expectMessage(expectError(j), "/obstacles/0/polygon/outer", "intersects itself");
}

TEST(SceneErrors, FewerThanThreeVertices) {
  json j = baseScene();
  j["objects"][1]["polygon"]["outer"] = json::parse("[[0, 0], [0.1, 0]]");
  expectMessage(expectError(j), "/objects/1/polygon/outer", "at least 3 vertices");
}

TEST(SceneErrors, HoleOutsideItsOuterLoop) {
  json j = baseScene();
  j["obstacles"][0]["polygon"]["holes"] = json::parse("[[[0.1, 0.1], [0.12, 0.1], [0.12, 0.12]]]");
  expectMessage(expectError(j), "/obstacles/0/polygon/holes/0", "outside the outer loop");
}

TEST(SceneErrors, ObjectOutsideTheWorkspaceAtStartOrGoal) {
  json j = baseScene();
  j["tasks"][0]["start"]["x"] = 0.02;  // the 3 in peg lying along x sticks out on the left
  expectMessage(expectError(j), "/tasks/0/start", "outside the workspace");
  j = baseScene();
  j["tasks"][0]["goal"]["y"] = 0.44;  // standing up (90°), it sticks out at the top
  expectMessage(expectError(j), "/tasks/0/goal", "outside the workspace");
}

TEST(SceneErrors, UnknownShapeId) {
  json j = baseScene();
  j["objects"][0]["shape"] = "no-such-shape";
  InputError e = expectError(j);
  expectMessage(e, "/objects/0/shape", "unknown shape id \"no-such-shape\"");
  j["objects"][0]["shape"] = "l-shap";
  e = expectError(j);
  EXPECT_NE(e.reason.find("nearest library shapes: l-shape"), std::string::npos) << "suggests the fix: " << e.what();
  j["objects"][0]["shape"] = "../environments/gap";  // not a way out of the library
  expectMessage(expectError(j), "/objects/0/shape", "unknown shape id");
}

TEST(SceneErrors, WrongTypes) {
  json j = baseScene();
  j["obstacles"] = json::object();
  expectMessage(expectError(j), "/obstacles", "expected an array, got an object");
  j = baseScene();
  j["workspace"] = "large";
  expectMessage(expectError(j), "/workspace", "expected [xmin, ymin, xmax, ymax]");
  j = baseScene();
  j["tasks"][0]["start"] = json::array({0.1, 0.1, 0});
  expectMessage(expectError(j), "/tasks/0/start", "expected an object, got an array");
  j = baseScene();
  j["objects"][0]["id"] = 7;
  expectMessage(expectError(j), "/objects/0/id", "expected a string");
  j = baseScene();
  j["tasks"][0]["goal"].erase("theta_deg");
  expectMessage(expectError(j), "/tasks/0/goal", "missing required key \"theta_deg\"");
}

TEST(SceneErrors, UnknownTopLevelKey) {
  json j = baseScene();
  j["obstacle"] = json::array();
  expectMessage(expectError(j), "/obstacle", "unknown key \"obstacle\"");
}

TEST(SceneErrors, TaskNamingAnUnknownObject) {
  json j = baseScene();
  j["tasks"][0]["object"] = "ghost";
  expectMessage(expectError(j), "/tasks/0/object", "unknown object \"ghost\"");
}

TEST(SceneErrors, DuplicateIds) {
  json j = baseScene();
  j["objects"][1]["id"] = "peg";
  expectMessage(expectError(j), "/objects/1/id", "duplicate id \"peg\"");
  j = baseScene();
  j["obstacles"][1]["id"] = "block";
  expectMessage(expectError(j), "/obstacles/1/id", "duplicate id \"block\"");
  j = baseScene();
  j["tasks"].push_back(j["tasks"][0]);
  expectMessage(expectError(j), "/tasks/1/id", "duplicate task id \"move\"");
}

TEST(SceneErrors, NonPositiveGridAndThickness) {
  json j = baseScene();
  j["grid"] = json::array({128, 128, 0});
  expectMessage(expectError(j), "/grid/2", "must be positive");
  j["grid"] = json::array({128, -4, 60});
  expectMessage(expectError(j), "/grid/1", "must be positive");
  j["grid"] = json::array({12.5, 128, 60});
  expectMessage(expectError(j), "/grid/0", "whole number");
  j = baseScene();
  j["obstacles"][1]["wall"]["thickness"] = 0;
  expectMessage(expectError(j), "/obstacles/1/wall/thickness", "must be positive");
}

TEST(SceneErrors, ObstacleNeedsExactlyOneGeometry) {
  json j = baseScene();
  j["obstacles"][1]["polygon"] = j["obstacles"][0]["polygon"];
  expectMessage(expectError(j), "/obstacles/1", "exactly one of \"polygon\" or \"wall\"");
}

TEST(SceneErrors, UnsupportedFormat) {
  json j = baseScene();
  j["format"] = "lcnp-scene/2";
  expectMessage(expectError(j), "/format", "unsupported format");
}

TEST(SceneErrors, MissingFileNamesIt) {
  try {
    loadScene("/nonexistent/scene.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file, "/nonexistent/scene.json");
    EXPECT_NE(e.reason.find("cannot open"), std::string::npos);
  }
}

TEST(SceneIO, TheDesignExampleLoads) {
  // DESIGN.md "Units and files", verbatim: other tools write exactly these keys.
  Scene s = parseSceneText(R"({"format": "lcnp-scene/1", "name": "peg-in-hole",
   "workspace": [0, 0, 0.4572, 0.4572],
   "grid": [128, 128, 60],
   "obstacles": [
     {"id": "block-left", "polygon": {"outer": [[0.1, 0.1], [0.2, 0.1], [0.2, 0.2]], "holes": []}},
     {"id": "wall-1", "wall": {"from": [0.0, 0.3], "to": [0.3, 0.3], "thickness": 0.0254}}],
   "objects": [
     {"id": "peg", "shape": "rect-1x3"},
     {"id": "part", "polygon": {"outer": [[0, 0], [0.1, 0], [0.1, 0.025], [0, 0.025]], "holes": []}}],
   "tasks": [
     {"id": "insert", "object": "peg",
      "start": {"x": 0.1, "y": 0.1, "theta_deg": 0}, "goal": {"x": 0.3, "y": 0.35, "theta_deg": 90},
      "tolerance": {"position": 0.005, "theta_deg": 6}}],
   "errors": {"push_direction_deg": 10, "position": 0.01, "theta_deg": 10}})",
                           "design.json");
  EXPECT_EQ(s.obstacles.size(), 2u);
  EXPECT_TRUE(s.obstacles[1].wall.has_value());
  EXPECT_EQ(s.objects.size(), 2u);
  EXPECT_NEAR(s.objects[1].file_offset.x, 0.05, 1e-12);
  EXPECT_NEAR(s.objects[1].file_offset.y, 0.0125, 1e-12);
  EXPECT_EQ(s.tasks[0].object, "peg");
  EXPECT_TRUE(s.warnings.empty());
  // That example's start overlaps block-left: not a load error, but reported.
  EXPECT_EQ(collidingObstacles(s, s.objects[0].polygon, s.tasks[0].start), std::vector<std::string>{"block-left"});
}

TEST(SceneErrors, MutatedFilesLoadOrFailWithInputErrorOnly) {
  // Every one-character edit of a valid file either loads or is an InputError, never another
  // exception or a crash.
  const std::string good = baseScene().dump(1);
  const std::string replacements = "\"[]{},:-.e9 0xn";
  std::mt19937 rng(12345);
  int loaded = 0, rejected = 0;
  for (int n = 0; n < 1500; ++n) {
    std::string t = good;
    size_t at = rng() % t.size();
    switch (rng() % 3) {
      case 0: t.erase(at, 1); break;
      case 1: t.insert(at, 1, replacements[rng() % replacements.size()]); break;
      default: t[at] = replacements[rng() % replacements.size()]; break;
    }
    try {
      parseSceneText(t, "mutant.json");
      ++loaded;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file, "mutant.json");
      EXPECT_FALSE(e.reason.empty());
      ++rejected;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not an InputError: " << e.what() << "\n" << t;
    }
  }
  EXPECT_GT(rejected, 100);
  EXPECT_GT(loaded, 10);
}

TEST(SceneIO, TaskLabelIsReadCheckedAndSavedBack) {
  json j = baseScene();
  Scene plain = parseScene(j, "scene.json");
  EXPECT_TRUE(plain.tasks[0].label.empty());  // optional: an unlabelled task stays unlabelled
  EXPECT_FALSE(sceneToJson(plain)["tasks"][0].contains("label"));
  for (const std::string& l : taskLabels()) {
    j["tasks"][0]["label"] = l;
    Scene s = parseScene(j, "scene.json");
    EXPECT_EQ(s.tasks[0].label, l);
    EXPECT_EQ(parseScene(sceneToJson(s), "again.json").tasks[0].label, l);  // save → load keeps it
  }
  j["tasks"][0]["label"] = "narrow";
  InputError e = expectError(j);
  expectMessage(e, "/tasks/0/label", "unknown task label \"narrow\"");
  for (const std::string& l : taskLabels()) EXPECT_NE(e.reason.find(l), std::string::npos) << "the message lists " << l;
  j["tasks"][0]["label"] = 3;
  expectMessage(expectError(j), "/tasks/0/label", "");
  // A scene built in memory is held to the same rule.
  Scene mem = plain;
  mem.tasks[0].label = "Gap";
  try {
    validateScene(mem);
    ADD_FAILURE() << "validateScene accepted the label \"Gap\"";
  } catch (const InputError& x) {
    EXPECT_NE(x.json_path.find("/tasks/0/label"), std::string::npos) << x.json_path;
  }
}
