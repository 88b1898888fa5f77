#pragma once
// The Session's commands, each declared once: name, domain, lane, argument schema, help and the
// function that runs it. Session::execute / submit look a command up here and run its guards; the
// web routes, the WebSocket, the studio's script and `lcnp describe` read the same table. Commands
// are registered by area (command_scene.cpp, command_run.cpp, command_car.cpp, command_query.cpp).
#include "core/util/error.h"

#include <nlohmann/json.hpp>

#include <functional>
#include <string>
#include <vector>

namespace lcnp {

class Session;

/// Which scene a command needs: a pushing scene, a car scene, or either.
enum class CommandDomain { Push, Car, Point, Any };
/// How a command runs. Immediate: on the caller's thread, never queued, never refused while busy
/// (pause, e-stop, reads of the latest snapshot). Queued: on the worker, refused while long work
/// goes. Long: like Queued, and may itself take long (a run, a C-space build, planning).
enum class CommandLane { Immediate, Queued, Long };
const char* commandDomainName(CommandDomain d);  // "push", "car", "point", "any"
const char* commandLaneName(CommandLane l);      // "immediate", "queued", "long"

/// An argument's JSON type. Params is an object {name: value} checked against the parameter specs.
enum class ArgType { Number, Integer, Bool, String, Object, Value, Params };
const char* argTypeName(ArgType t);

struct ArgSpec {
  std::string name;
  ArgType type = ArgType::Number;
  bool required = false;
  std::string help;
  double min = -1e300, max = 1e300;  // for Number and Integer
};

struct CommandSpec {
  std::string name;
  CommandDomain domain = CommandDomain::Any;
  CommandLane lane = CommandLane::Queued;
  std::vector<ArgSpec> args;
  std::string help;
  /// Runs the command (on the worker unless the lane is Immediate) with its checked arguments.
  std::function<nlohmann::json(Session&, const nlohmann::json& args)> run;
  bool resumes = false;      // clears a pause when asked for (queued), not when it starts: "run"
  bool edits_scene = false;  // changes the scene: supersedes long work instead of being refused (Session::supersede)
  bool needs_free_poses = false;  // plan, step, run: refused while a start or goal is blocked (pose_check.h)
  bool superseded = false;   // a Queued command that a scene edit cancels like a Long one (facets)
};

/// The command is for the other domain (a pushing command in a car session or the reverse).
struct DomainError : InputError {
  using InputError::InputError;
};
/// Long work is going on the session's worker; a synchronous command would wait for it.
struct BusyError : InputError {
  using InputError::InputError;
};
/// What the command reads does not exist yet (no C-space for a slice, no path for next_segment).
struct NotReadyError : InputError {
  using InputError::InputError;
};

/// The start or goal is inside an obstacle and not accepted: plan, step and run wait for accept_snap
/// or a move (a NotReadyError, so the web answers 409).
struct BlockedPoseError : NotReadyError {
  using NotReadyError::NotReadyError;
};

/// Whether a scene edit cancels the command's job (running or queued): the Long commands that are
/// not edits themselves, and those marked `superseded`.
bool supersedable(const CommandSpec& c);

/// Every command, in name order.
const std::vector<CommandSpec>& commandSpecs();
/// The command of that name, or null.
const CommandSpec* findCommand(const std::string& name);
/// The command named by {"cmd": NAME, ...}; InputError at /cmd when malformed or unknown.
const CommandSpec& commandOf(const nlohmann::json& cmd);
/// Checks the arguments of a command object against the schema: types, ranges, required ones and
/// no unknown keys ("cmd" and "async" aside). InputError at /<arg>.
void checkArgs(const CommandSpec& spec, const nlohmann::json& cmd);
/// The table as JSON: [{name, domain, lane, help, args: [{name, type, required, help, min, max}]}].
nlohmann::json commandSpecsJson();

// Registration by area (command_*.cpp); commandSpecs() calls each once.
void addSceneCommands(std::vector<CommandSpec>& out);
void addRunCommands(std::vector<CommandSpec>& out);
void addCarCommands(std::vector<CommandSpec>& out);
void addPointCommands(std::vector<CommandSpec>& out);
void addQueryCommands(std::vector<CommandSpec>& out);

} // namespace lcnp
