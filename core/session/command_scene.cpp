// The scene commands: load a pushing or a car scene, pick the task, edit start, goal, obstacles and
// objects (each edit undoable: undo, redo), set parameters and the World backend. An edit
// supersedes long work on the old scene instead of being refused (Session::supersede).
#include "core/session/command.h"
#include "core/session/session_state.h"

#include "core/scene/scene_io.h"

namespace lcnp {

namespace {
Pose2 poseArg(const nlohmann::json& c) {
  return {c.at("x").get<double>(), c.at("y").get<double>(), degToRad(c.value("theta_deg", 0.0))};
}

Obstacle obstacleArg(const nlohmann::json& j) {
  if (!j.contains("id") || !j["id"].is_string()) throw InputError("", "/obstacle/id", "an obstacle needs a string id");
  Obstacle o;
  o.id = j["id"].get<std::string>();
  if (j.contains("polygon")) {
    o.polygon = polygonFromJson(j["polygon"], "", "/obstacle/polygon");
  } else if (j.contains("wall")) {
    try {
      const auto& w = j["wall"];
      Wall wall{{w.at("from").at(0).get<double>(), w.at("from").at(1).get<double>()},
                {w.at("to").at(0).get<double>(), w.at("to").at(1).get<double>()},
                w.value("thickness", kDefaultWallThickness)};
      o.wall = wall;
      o.polygon.outer = wallRectangle(wall.from, wall.to, wall.thickness);
    } catch (const nlohmann::json::exception&) {
      throw InputError("", "/obstacle/wall", "expected {from: [x, y], to: [x, y], thickness}");
    }
  } else {
    throw InputError("", "/obstacle", "an obstacle needs a polygon or a wall");
  }
  return o;
}

// A command that changes the scene (CommandSpec::edits_scene).
CommandSpec editing(CommandSpec c) {
  c.edits_scene = true;
  return c;
}

const ArgSpec kPath{"path", ArgType::String, false, "a scene file, a library name or point:NAME"};
const ArgSpec kScene{"scene", ArgType::Object, false, "an inline scene document (lcnp-scene/1 or lcnp-car-scene/1)"};
const std::vector<ArgSpec> kPose = {{"x", ArgType::Number, true, "metres"},
                                    {"y", ArgType::Number, true, "metres"},
                                    {"theta_deg", ArgType::Number, false, "degrees (default 0)"},
                                    {"task", ArgType::String, false, "the task (default the selected one)"}};
} // namespace

void addSceneCommands(std::vector<CommandSpec>& out) {
  // a pushing scene or a car scene, told apart by its format (or, for a library name, its folder)
  auto load = [](Session& s, const nlohmann::json& c, bool car_only) -> nlohmann::json {
    const bool posted = c.contains("scene");
    if (!posted && !c.contains("path")) throw InputError("", "/path", "load needs \"scene\" (object) or \"path\"");
    const std::string path = posted ? "" : c["path"].get<std::string>();
    if (!car_only && !posted && isPointSceneRef(path)) {
      s.doSetPointScene(path);
      return {{"ok", true}, {"domain", "point"}, {"scene", s.st_->point_scene_name}};
    }
    const bool car = car_only || (posted ? isCarSceneJson(c["scene"]) : isCarSceneRef(path));
    if (car) {
      s.doSetCarScene(posted ? parseCarScene(c["scene"], "<posted car scene>") : loadCarScene(resolveCarScenePath(path)));
      return {{"ok", true}, {"domain", "car"}, {"scene", s.st_->car_scene->name}};
    }
    s.doSetScene(posted ? parseScene(c["scene"], "<posted scene>") : loadScene(resolveScenePath(path)));
    return {{"ok", true}, {"domain", "push"}, {"task", s.st_->task_id}};
  };
  out.push_back(editing({"load", CommandDomain::Any, CommandLane::Queued, {kPath, kScene},
                 "opens a pushing scene or a car scene (by its format, or for a name by its folder), or the point "
                 "robot's scene (point:fig1-3, point:fig1-4b)",
                 [load](Session& s, const nlohmann::json& c) { return load(s, c, false); }}));
  out.push_back(editing({"load_car", CommandDomain::Any, CommandLane::Queued, {kPath, kScene}, "opens a car scene (docs/car.md)",
                 [load](Session& s, const nlohmann::json& c) { return load(s, c, true); }}));
  out.push_back(editing({"select_task", CommandDomain::Push, CommandLane::Queued,
                 {{"id", ArgType::String, false, "the task id (default the scene's first)"}}, "selects a task of the scene",
                 [](Session& s, const nlohmann::json& c) -> nlohmann::json {
                   s.doSelectTask(c.value("id", std::string()));
                   return {{"ok", true}, {"task", s.st_->task_id}};
                 }}));
  out.push_back(editing({"set_start", CommandDomain::Push, CommandLane::Queued, kPose, "moves a task's start pose",
                 [](Session& s, const nlohmann::json& c) -> nlohmann::json {
                   s.setStart(poseArg(c), c.value("task", std::string()));
                   return {{"ok", true}};
                 }}));
  out.push_back(editing({"set_goal", CommandDomain::Push, CommandLane::Queued, kPose, "moves a task's goal pose",
                 [](Session& s, const nlohmann::json& c) -> nlohmann::json {
                   s.setGoal(poseArg(c), c.value("task", std::string()));
                   return {{"ok", true}};
                 }}));
  out.push_back(editing({"add_obstacle", CommandDomain::Push, CommandLane::Queued,
                 {{"obstacle", ArgType::Object, true, "{id, polygon} or {id, wall: {from, to, thickness}}"}},
                 "adds an obstacle to the scene", [](Session& s, const nlohmann::json& c) -> nlohmann::json {
                   s.addObstacle(obstacleArg(c["obstacle"]));
                   return {{"ok", true}};
                 }}));
  out.push_back(editing({"move_obstacle", CommandDomain::Push, CommandLane::Queued,
                 {{"id", ArgType::String, true, "the obstacle"}, {"dx", ArgType::Number, false, "metres"},
                  {"dy", ArgType::Number, false, "metres"}},
                 "translates an obstacle (its polygon and wall)", [](Session& s, const nlohmann::json& c) -> nlohmann::json {
                   s.moveObstacle(c["id"].get<std::string>(), {c.value("dx", 0.0), c.value("dy", 0.0)});
                   return {{"ok", true}};
                 }}));
  out.push_back(editing({"remove_obstacle", CommandDomain::Push, CommandLane::Queued, {{"id", ArgType::String, true, "the obstacle"}},
                 "removes an obstacle", [](Session& s, const nlohmann::json& c) -> nlohmann::json {
                   s.removeObstacle(c["id"].get<std::string>());
                   return {{"ok", true}};
                 }}));
  out.push_back(editing({"rotate_obstacle", CommandDomain::Push, CommandLane::Queued,
                 {{"id", ArgType::String, true, "the obstacle"}, {"deg", ArgType::Number, true, "degrees, counter-clockwise"}},
                 "turns an obstacle about its area centroid (a wall's segment turns with it)",
                 [](Session& s, const nlohmann::json& c) -> nlohmann::json {
                   s.rotateObstacle(c["id"].get<std::string>(), degToRad(c["deg"].get<double>()));
                   return {{"ok", true}};
                 }}));
  out.push_back(editing({"set_obstacle", CommandDomain::Push, CommandLane::Queued,
                 {{"obstacle", ArgType::Object, true, "{id, polygon} or {id, wall: {from, to, thickness}}: the new shape of obstacle id"}},
                 "replaces an obstacle's shape, polygon or pose (the studio commits a drag with it)",
                 [](Session& s, const nlohmann::json& c) -> nlohmann::json {
                   s.replaceObstacle(obstacleArg(c["obstacle"]));
                   return {{"ok", true}};
                 }}));
  out.push_back(editing({"remove_object", CommandDomain::Push, CommandLane::Queued, {{"id", ArgType::String, true, "the object"}},
                 "removes an object and the tasks that push it (refused when no task would be left)",
                 [](Session& s, const nlohmann::json& c) -> nlohmann::json {
                   s.removeObject(c["id"].get<std::string>());
                   return {{"ok", true}, {"task", s.st_->task_id}};
                 }}));
  out.push_back(editing({"set_object_shape", CommandDomain::Push, CommandLane::Queued,
                 {{"id", ArgType::String, true, "the object"}, {"shape", ArgType::String, true, "a library shape (assets/shapes/)"}},
                 "gives an object a library shape", [](Session& s, const nlohmann::json& c) -> nlohmann::json {
                   s.setObjectShape(c["id"].get<std::string>(), c["shape"].get<std::string>());
                   return {{"ok", true}};
                 }}));
  out.push_back(editing({"undo", CommandDomain::Push, CommandLane::Queued, {},
                 "undoes the last scene edit (the session keeps the last " + std::to_string(Session::kUndoDepth) +
                     "; loading a scene clears them)",
                 [](Session& s, const nlohmann::json&) -> nlohmann::json {
                   s.undo();
                   return {{"ok", true}, {"undo", s.st_->undo.size()}, {"redo", s.st_->redo.size()}};
                 }}));
  out.push_back(editing({"redo", CommandDomain::Push, CommandLane::Queued, {}, "redoes the scene edit undo undid last",
                 [](Session& s, const nlohmann::json&) -> nlohmann::json {
                   s.redo();
                   return {{"ok", true}, {"undo", s.st_->undo.size()}, {"redo", s.st_->redo.size()}};
                 }}));
  out.push_back({"set_param", CommandDomain::Any, CommandLane::Queued,
                 {{"name", ArgType::String, true, "a parameter (the params command lists them)"},
                  {"value", ArgType::Value, true, "its value"}},
                 "sets one parameter", [](Session& s, const nlohmann::json& c) -> nlohmann::json {
                   s.setParam(c["name"].get<std::string>(), c["value"]);
                   return {{"ok", true}};
                 }});
  out.push_back({"set_params", CommandDomain::Any, CommandLane::Queued,
                 {{"values", ArgType::Params, true, "{name: value, …}"}}, "sets several parameters, all or none",
                 [](Session& s, const nlohmann::json& c) -> nlohmann::json {
                   s.setParams(c["values"]);
                   return {{"ok", true}};
                 }});
  out.push_back({"profile", CommandDomain::Any, CommandLane::Queued,
                 {{"name", ArgType::String, true, "a profile: default, thesis or calibrated (params lists them)"}},
                 "starts the parameters again from a profile on the scene (core/session/profiles.h)",
                 [](Session& s, const nlohmann::json& c) -> nlohmann::json {
                   s.setProfile(c["name"].get<std::string>());
                   auto snap = s.snapshot();
                   return {{"ok", true}, {"profile", snap->profile}, {"values", snap->params}};
                 }});
  out.push_back({"set_backend", CommandDomain::Any, CommandLane::Queued,
                 {{"name", ArgType::String, true, "sim, rig, or another registered backend"},
                  {"options", ArgType::Object, false, "the backend's options, e.g. {\"address\": \"HOST:PORT\"}"}},
                 "chooses the World backend of the next run (no restart needed)",
                 [](Session& s, const nlohmann::json& c) -> nlohmann::json {
                   const nlohmann::json options = c.value("options", nlohmann::json::object());
                   if (options.contains("address") && !options["address"].is_string())
                     throw InputError("", "/options/address", "\"options.address\" must be a string HOST:PORT");
                   s.setBackend(c["name"].get<std::string>(), options);
                   return {{"ok", true}, {"backend", s.st_->backend}, {"backends", Session::backends()},
                           {"status", s.backendStatus()}};
                 }});
}

} // namespace lcnp
