#include "core/session/command.h"

#include "core/session/params.h"

#include <algorithm>
#include <cmath>

namespace lcnp {

const char* commandDomainName(CommandDomain d) {
  switch (d) {
    case CommandDomain::Push: return "push";
    case CommandDomain::Car: return "car";
    case CommandDomain::Point: return "point";
    case CommandDomain::Any: return "any";
  }
  return "?";
}

const char* commandLaneName(CommandLane l) {
  switch (l) {
    case CommandLane::Immediate: return "immediate";
    case CommandLane::Queued: return "queued";
    case CommandLane::Long: return "long";
  }
  return "?";
}

const char* argTypeName(ArgType t) {
  switch (t) {
    case ArgType::Number: return "number";
    case ArgType::Integer: return "integer";
    case ArgType::Bool: return "bool";
    case ArgType::String: return "string";
    case ArgType::Object: return "object";
    case ArgType::Value: return "value";
    case ArgType::Params: return "params";
  }
  return "?";
}

bool supersedable(const CommandSpec& c) { return c.superseded || (c.lane == CommandLane::Long && !c.edits_scene); }

const std::vector<CommandSpec>& commandSpecs() {
  static const std::vector<CommandSpec> table = [] {
    std::vector<CommandSpec> v;
    addSceneCommands(v);
    addRunCommands(v);
    addCarCommands(v);
    addPointCommands(v);
    addQueryCommands(v);
    std::sort(v.begin(), v.end(), [](const CommandSpec& a, const CommandSpec& b) { return a.name < b.name; });
    return v;
  }();
  return table;
}

const CommandSpec* findCommand(const std::string& name) {
  const auto& t = commandSpecs();
  auto it = std::lower_bound(t.begin(), t.end(), name, [](const CommandSpec& c, const std::string& n) { return c.name < n; });
  return it != t.end() && it->name == name ? &*it : nullptr;
}

const CommandSpec& commandOf(const nlohmann::json& cmd) {
  if (!cmd.is_object() || !cmd.contains("cmd") || !cmd["cmd"].is_string())
    throw InputError("", "/cmd", "a command is an object with a string \"cmd\"");
  const std::string name = cmd["cmd"].get<std::string>();
  if (const CommandSpec* c = findCommand(name)) return *c;
  throw InputError("", "/cmd", "unknown command '" + name + "' (see the describe command)");
}

namespace {
bool typeOk(const nlohmann::json& v, ArgType t) {
  switch (t) {
    case ArgType::Number: return v.is_number();
    case ArgType::Integer: return v.is_number_integer();
    case ArgType::Bool: return v.is_boolean();
    case ArgType::String: return v.is_string();
    case ArgType::Object:
    case ArgType::Params: return v.is_object();
    case ArgType::Value: return v.is_number() || v.is_string() || v.is_boolean();
  }
  return false;
}
const char* expected(ArgType t) {
  switch (t) {
    case ArgType::Number: return "expected a number";
    case ArgType::Integer: return "expected a whole number";
    case ArgType::Bool: return "expected true or false";
    case ArgType::String: return "expected a string";
    case ArgType::Object: return "expected an object";
    case ArgType::Value: return "expected a number, a string or a bool";
    case ArgType::Params: return "expected an object {name: value}";
  }
  return "wrong type";
}
std::string number(double x) {
  std::string s = std::to_string(x);
  s.erase(s.find_last_not_of('0') + 1);
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}
} // namespace

void checkArgs(const CommandSpec& spec, const nlohmann::json& cmd) {
  for (const ArgSpec& a : spec.args) {
    const std::string at = "/" + a.name;
    if (!cmd.contains(a.name)) {
      if (a.required) throw InputError("", at, spec.name + " needs \"" + a.name + "\" (" + argTypeName(a.type) + ")");
      continue;
    }
    const nlohmann::json& v = cmd[a.name];
    if (!typeOk(v, a.type)) throw InputError("", at, expected(a.type));
    if ((a.type == ArgType::Number || a.type == ArgType::Integer) &&
        (!std::isfinite(v.get<double>()) || v.get<double>() < a.min || v.get<double>() > a.max))
      throw InputError("", at, "must be in [" + number(a.min) + ", " + number(a.max) + "]");
    if (a.type == ArgType::Params) Params().fromJson(v);  // names, kinds and ranges, before anything runs
  }
  for (auto it = cmd.begin(); it != cmd.end(); ++it) {
    if (it.key() == "cmd" || it.key() == "async") continue;
    const bool known = std::any_of(spec.args.begin(), spec.args.end(), [&](const ArgSpec& a) { return a.name == it.key(); });
    if (!known) {
      std::string names;
      for (const ArgSpec& a : spec.args) names += (names.empty() ? "" : ", ") + a.name;
      throw InputError("", "/" + it.key(),
                       "unknown key for " + spec.name + " (it takes " + (names.empty() ? std::string("none") : names) + ")");
    }
  }
}

nlohmann::json commandSpecsJson() {
  nlohmann::json out = nlohmann::json::array();
  for (const CommandSpec& c : commandSpecs()) {
    nlohmann::json args = nlohmann::json::array();
    for (const ArgSpec& a : c.args) {
      nlohmann::json j = {{"name", a.name}, {"type", argTypeName(a.type)}, {"required", a.required}, {"help", a.help}};
      if (a.min > -1e300) j["min"] = a.min;
      if (a.max < 1e300) j["max"] = a.max;
      args.push_back(j);
    }
    out.push_back({{"name", c.name}, {"domain", commandDomainName(c.domain)}, {"lane", commandLaneName(c.lane)},
                   {"help", c.help}, {"args", args}, {"edits_scene", c.edits_scene}});
  }
  return out;
}

} // namespace lcnp
