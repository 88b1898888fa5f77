#include "core/exec/runlog.h"
#include "core/scene/json_read.h"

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
  if (!r.note.empty()) j["note"] = r.note;
  return j;
}

LogRecord logRecordFromJson(const nlohmann::json& j, const std::string& file, int line) {
  try {
    LogRecord r;
    r.cycle = j.at("cycle").get<int>();
    r.t = j.at("t").get<double>();
    r.plan = j.value("plan", 0);
    r.segment = j.at("segment").get<int>();
    r.target = poseOf(j.at("target"));
    r.sensed = poseOf(j.at("sensed"));
    const auto& c = j.at("cell");
    r.cell = {c.at(0).get<int>(), c.at(1).get<int>(), c.at(2).get<int>()};
    r.context = j.at("context").get<int>();
    r.controller = j.at("controller").get<int>();
    r.entry = j.value("entry", -1);
    r.action = j.at("action").get<int>();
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

std::string toJsonLines(const std::vector<LogRecord>& records) {
  std::string out;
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
    out.push_back(logRecordFromJson(j, file, n));
  }
  return out;
}

void writeRunLog(const std::string& path, const std::vector<LogRecord>& records) {
  writeFileAtomic(path, toJsonLines(records));
}

std::vector<LogRecord> readRunLog(const std::string& path) {
  return parseJsonLines(jsonread::readBounded(path, kMaxRunLogBytes), path);
}

} // namespace lcnp
