#include "core/exec/runlog.h"
#include "core/scene/json_read.h"

#include <climits>
#include <cmath>

#include "core/util/error.h"
#include "core/util/files.h"

#include <sstream>

namespace lcnp {

namespace {
nlohmann::json pose(const Pose2& p) { return {{"x", p.x}, {"y", p.y}, {"theta_deg", radToDeg(p.theta)}}; }
Pose2 poseOf(const nlohmann::json& j) {
  return {j.at("x").get<double>(), j.at("y").get<double>(), degToRad(j.at("theta_deg").get<double>())};
}
} // namespace

nlohmann::json toJson(const LogRecord& r) {
  nlohmann::json j = {{"cycle", r.cycle}, {"t", r.t}, {"plan", r.plan}, {"segment", r.segment},
                      {"target", pose(r.target)}, {"sensed", pose(r.sensed)},
                      {"cell", {r.cell.i, r.cell.j, r.cell.k}}, {"context", r.context},
                      {"controller", r.controller}, {"entry", r.entry}, {"action", r.action},
                      {"outcome", r.outcome}};
  j["true"] = r.true_pose ? pose(*r.true_pose) : nlohmann::json();
  j["push"] = r.push ? nlohmann::json{r.push->start.x, r.push->start.y, r.push->delta.x, r.push->delta.y} : nlohmann::json();
  if (r.possible_contexts > 0) j["possible_contexts"] = r.possible_contexts;
  if (!r.note.empty()) j["note"] = r.note;
  return j;
}

LogRecord logRecordFromJson(const nlohmann::json& j, const std::string& file, int line) {
  // A whole number within int's range: get<int>() of a float such as 1e308 is undefined behaviour
  // (found by the run-log fuzz target).
  auto integer = [&](const nlohmann::json& v, const std::string& key) {
    const bool whole = v.is_number_integer() || (v.is_number_float() && std::floor(v.get<double>()) == v.get<double>());
    if (!whole || v.get<double>() < INT_MIN || v.get<double>() > INT_MAX)
      throw InputError(file, "line " + std::to_string(line) + "/" + key, "expected a whole number within int range, got " + v.dump());
    return v.is_number_integer() ? int(v.get<int64_t>()) : int(v.get<double>());
  };
  auto optionalInt = [&](const char* key, int def) { return j.contains(key) ? integer(j[key], key) : def; };
  try {
    LogRecord r;
    r.cycle = integer(j.at("cycle"), "cycle");
    r.t = j.at("t").get<double>();
    r.plan = optionalInt("plan", 0);
    r.segment = integer(j.at("segment"), "segment");
    r.target = poseOf(j.at("target"));
    r.sensed = poseOf(j.at("sensed"));
    const auto& c = j.at("cell");
    r.cell = {integer(c.at(0), "cell/0"), integer(c.at(1), "cell/1"), integer(c.at(2), "cell/2")};
    r.context = integer(j.at("context"), "context");
    r.controller = integer(j.at("controller"), "controller");
    r.entry = optionalInt("entry", -1);
    r.possible_contexts = optionalInt("possible_contexts", 0);
    r.action = integer(j.at("action"), "action");
    r.outcome = j.at("outcome").get<std::string>();
    if (j.contains("true") && !j["true"].is_null()) r.true_pose = poseOf(j["true"]);
    if (j.contains("push") && !j["push"].is_null()) {
      const auto& p = j["push"];
      r.push = PushAction{{p.at(0).get<double>(), p.at(1).get<double>()}, {p.at(2).get<double>(), p.at(3).get<double>()}};
    }
    r.note = j.value("note", std::string());
    return r;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file, "line " + std::to_string(line), std::string("bad run-log record: ") + e.what());
  }
}

std::string toJsonLines(const std::vector<LogRecord>& records, const nlohmann::json& header) {
  std::string out;
  if (!header.is_null()) out += nlohmann::json{{"header", header}}.dump() + "\n";
  for (const LogRecord& r : records) out += toJson(r).dump() + "\n";
  return out;
}

std::vector<LogRecord> parseJsonLines(const std::string& text, const std::string& file) {
  std::vector<LogRecord> out;
  std::istringstream in(text);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    nlohmann::json j;
    try {
      j = jsonread::parseText(line, file);
    } catch (const InputError& e) {
      throw InputError(file, "line " + std::to_string(n) + e.json_path, "not JSON: " + e.reason);
    }
    if (j.is_object() && j.contains("header") && !j.contains("cycle")) continue;  // the run's profile line
    out.push_back(logRecordFromJson(j, file, n));
  }
  return out;
}

nlohmann::json runLogHeader(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    return j.is_object() && j.contains("header") && !j.contains("cycle") ? j["header"] : nlohmann::json();
  }
  return nullptr;
}

void writeRunLog(const std::string& path, const std::vector<LogRecord>& records, const nlohmann::json& header) {
  writeFileAtomic(path, toJsonLines(records, header));
}

std::vector<LogRecord> readRunLog(const std::string& path) {
  return parseJsonLines(jsonread::readBounded(path, kMaxRunLogBytes), path);
}

} // namespace lcnp
