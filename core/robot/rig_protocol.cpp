#include "core/robot/rig_protocol.h"
#include "core/scene/json_read.h"

#include "core/util/error.h"

#include <array>
#include <cstdint>
#include <cmath>

namespace lcnp {

using nlohmann::json;

namespace {

const char* const kLine = "rig line";

[[noreturn]] void bad(const std::string& path, const std::string& reason) { throw InputError(kLine, path, reason); }

const json& field(const json& j, const char* key) {
  auto it = j.find(key);
  if (it == j.end()) bad(std::string("/") + key, "missing");
  return *it;
}

double num(const json& j, const char* key) {
  const json& v = field(j, key);
  if (!v.is_number()) bad(std::string("/") + key, "expects a number");
  double d = v.get<double>();
  if (!std::isfinite(d)) bad(std::string("/") + key, "must be finite");
  return d;
}
double num(const json& j, const char* key, double def) { return j.contains(key) ? num(j, key) : def; }

int64_t integer(const json& j, const char* key) {
  const json& v = field(j, key);
  if (!v.is_number_integer()) bad(std::string("/") + key, "expects an integer");
  if (v.is_number_unsigned() && v.get<uint64_t>() > uint64_t(INT64_MAX)) bad(std::string("/") + key, "out of range");
  return v.get<int64_t>();
}
int64_t integer(const json& j, const char* key, int64_t def) { return j.contains(key) ? integer(j, key) : def; }
// An int field: in [lo, hi] before it is narrowed (2^32 + 1 must not become 1).
int intIn(const json& j, const char* key, int64_t def, int64_t lo, int64_t hi) {
  const int64_t v = integer(j, key, def);
  if (v < lo || v > hi) bad(std::string("/") + key, "must lie in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return int(v);
}

std::string str(const json& j, const char* key) {
  const json& v = field(j, key);
  if (!v.is_string()) bad(std::string("/") + key, "expects a string");
  return v.get<std::string>();
}
std::string str(const json& j, const char* key, const std::string& def) { return j.contains(key) ? str(j, key) : def; }

bool boolean(const json& j, const char* key, bool def) {
  if (!j.contains(key)) return def;
  if (!j[key].is_boolean()) bad(std::string("/") + key, "expects true or false");
  return j[key].get<bool>();
}

json jointsJson(const Joints& q) {
  json a = json::array();
  for (int i = 0; i < 6; ++i) a.push_back(q[i]);
  return a;
}

Joints jointsOf(const json& v, const std::string& path) {
  if (!v.is_array() || v.size() != 6) bad(path, "expects 6 joint angles (radians)");
  Joints q;
  for (int i = 0; i < 6; ++i) {
    if (!v[i].is_number()) bad(path + "/" + std::to_string(i), "expects a number");
    q[i] = v[i].get<double>();
    if (!std::isfinite(q[i])) bad(path + "/" + std::to_string(i), "must be finite");
  }
  return q;
}

Interpolation interpOf(const json& j, const std::string& path) {
  if (!j.is_string()) bad(path, "expects \"linear\", \"qlq\" or \"quintic\"");
  auto k = parseInterpolation(j.get<std::string>());
  if (!k) bad(path, "unknown interpolation '" + j.get<std::string>() + "' (linear, qlq, quintic)");
  return *k;
}

json segmentJson(const JointSegment& s) {
  return {{"q0", jointsJson(s.q0)},
          {"q1", jointsJson(s.q1)},
          {"interp", interpolationName(s.scaling.kind)},
          {"T", s.scaling.T},
          {"tb", s.scaling.tb}};
}

JointSegment segmentOf(const json& v, const std::string& path) {
  if (!v.is_object()) bad(path, "expects a segment object {q0, q1, interp, T, tb}");
  JointSegment s;
  s.q0 = jointsOf(field(v, "q0"), path + "/q0");
  s.q1 = jointsOf(field(v, "q1"), path + "/q1");
  s.scaling.kind = interpOf(field(v, "interp"), path + "/interp");
  try {
    s.scaling.T = num(v, "T");
    s.scaling.tb = num(v, "tb", 0.0);
  } catch (const InputError& e) {
    bad(path + e.json_path, e.reason);
  }
  if (s.scaling.T < 0) bad(path + "/T", "duration must be >= 0");
  if (s.scaling.tb < 0 || s.scaling.tb > s.scaling.T / 2 + 1e-12) bad(path + "/tb", "blend time must lie in [0, T/2]");
  return s;
}

struct ToJson {
  json operator()(const RigHello& m) const {
    json j{{"protocol", m.protocol}, {"name", m.name},         {"role", m.role},
           {"rate_hz", m.rate_hz},   {"time_scale", m.time_scale}, {"heartbeat_ms", m.heartbeat_ms},
           {"timeout_ms", m.timeout_ms}, {"t", m.t}};
    if (m.joints) j["joints"] = jointsJson(*m.joints);
    return j;
  }
  json operator()(const RigHeartbeat& m) const { return {{"seq", m.seq}, {"t", m.t}}; }
  json operator()(const RigTrajectory& m) const {
    json segs = json::array();
    for (const JointSegment& s : m.trajectory.segments) segs.push_back(segmentJson(s));
    return {{"id", m.id}, {"segments", segs}};
  }
  json operator()(const RigJointCommand& m) const {
    return {{"id", m.id}, {"target", jointsJson(m.target)}, {"interp", interpolationName(m.interp)}, {"speed", m.speed}};
  }
  json operator()(const RigAck& m) const { return {{"id", m.id}, {"duration", m.duration}}; }
  json operator()(const RigReject& m) const { return {{"id", m.id}, {"reason", m.reason}}; }
  json operator()(const RigDone& m) const { return {{"id", m.id}, {"t", m.t}, {"aborted", m.aborted}}; }
  json operator()(const RigStatusRequest&) const { return json::object(); }
  json operator()(const RigStatus& m) const {
    return {{"t", m.t},           {"joints", jointsJson(m.joints)}, {"moving", m.moving}, {"queue", m.queue},
            {"active_id", m.active_id}, {"progress", m.progress}, {"estop", m.estop}, {"faults", m.faults},
            {"frames", m.frames}, {"trajectories", m.trajectories}};
  }
  json operator()(const RigFrameRequest& m) const { return {{"id", m.id}, {"encoding", m.encoding}}; }
  json operator()(const RigFrame& m) const {
    return {{"id", m.id},       {"index", m.index},   {"stamp_s", m.stamp_s},   {"t", m.t},
            {"width", m.width}, {"height", m.height}, {"encoding", m.encoding}, {"data", m.data}};
  }
  json operator()(const RigEStop&) const { return json::object(); }
  json operator()(const RigEStopRelease&) const { return json::object(); }
  json operator()(const RigFault& m) const { return {{"fault", m.fault}, {"detail", m.detail}, {"t", m.t}}; }
  json operator()(const RigError& m) const { return {{"reason", m.reason}}; }
  json operator()(const RigSetObjectPose& m) const {
    return {{"pose", {{"x", m.pose.x}, {"y", m.pose.y}, {"theta_deg", radToDeg(m.pose.theta)}}}};
  }
};

struct TypeName {
  const char* operator()(const RigHello&) const { return "hello"; }
  const char* operator()(const RigHeartbeat&) const { return "heartbeat"; }
  const char* operator()(const RigTrajectory&) const { return "trajectory"; }
  const char* operator()(const RigJointCommand&) const { return "joint_command"; }
  const char* operator()(const RigAck&) const { return "ack"; }
  const char* operator()(const RigReject&) const { return "reject"; }
  const char* operator()(const RigDone&) const { return "done"; }
  const char* operator()(const RigStatusRequest&) const { return "status_request"; }
  const char* operator()(const RigStatus&) const { return "status"; }
  const char* operator()(const RigFrameRequest&) const { return "frame_request"; }
  const char* operator()(const RigFrame&) const { return "frame"; }
  const char* operator()(const RigEStop&) const { return "estop"; }
  const char* operator()(const RigEStopRelease&) const { return "estop_release"; }
  const char* operator()(const RigFault&) const { return "fault"; }
  const char* operator()(const RigError&) const { return "error"; }
  const char* operator()(const RigSetObjectPose&) const { return "sim_set_pose"; }
};

} // namespace

std::string rigMessageType(const RigMessage& m) { return std::visit(TypeName{}, m); }

json rigToJson(const RigMessage& m) {
  json j = std::visit(ToJson{}, m);
  j["type"] = rigMessageType(m);
  return j;
}

// Reasons may quote a peer's bytes: invalid UTF-8 is replaced rather than thrown on.
std::string encodeRigLine(const RigMessage& m) { return jsonread::dumpSafe(rigToJson(m)); }

RigMessage rigFromJson(const json& j) {
  if (!j.is_object()) bad("", "a message is a JSON object");
  const std::string type = str(j, "type");
  if (type == "hello") {
    RigHello m;
    if (!j.contains("protocol")) bad("/protocol", "missing");
    m.protocol = intIn(j, "protocol", 0, 0, 1000000);
    m.name = str(j, "name", "");
    m.role = str(j, "role", "");
    m.rate_hz = num(j, "rate_hz", 0.0);
    m.time_scale = num(j, "time_scale", 1.0);
    if (!(m.time_scale > 0)) bad("/time_scale", "must be positive");
    m.heartbeat_ms = intIn(j, "heartbeat_ms", kRigHeartbeatMs, 1, 3600000);
    m.timeout_ms = intIn(j, "timeout_ms", kRigLinkTimeoutMs, 1, 3600000);
    m.t = num(j, "t", 0.0);
    if (j.contains("joints")) m.joints = jointsOf(j["joints"], "/joints");
    return m;
  }
  if (type == "heartbeat") {
    RigHeartbeat m;
    int64_t s = integer(j, "seq", 0);
    if (s < 0) bad("/seq", "must be >= 0");
    m.seq = uint64_t(s);
    m.t = num(j, "t", 0.0);
    return m;
  }
  if (type == "trajectory") {
    RigTrajectory m;
    m.id = integer(j, "id");
    const json& segs = field(j, "segments");
    if (!segs.is_array() || segs.empty()) bad("/segments", "expects a non-empty array of segments");
    for (size_t i = 0; i < segs.size(); ++i)
      m.trajectory.segments.push_back(segmentOf(segs[i], "/segments/" + std::to_string(i)));
    return m;
  }
  if (type == "joint_command") {
    RigJointCommand m;
    m.id = integer(j, "id");
    m.target = jointsOf(field(j, "target"), "/target");
    if (j.contains("interp")) m.interp = interpOf(j["interp"], "/interp");
    m.speed = num(j, "speed", 1.0);
    // A tiny speed scales the rates to nothing: the segment cannot be planned (it threw once).
    if (!(m.speed >= kRigMinSpeed && m.speed <= 1)) bad("/speed", "must lie in [0.001, 1]");
    return m;
  }
  if (type == "ack") return RigAck{integer(j, "id"), num(j, "duration", 0.0)};
  if (type == "reject") return RigReject{integer(j, "id"), str(j, "reason")};
  if (type == "done") return RigDone{integer(j, "id"), num(j, "t", 0.0), boolean(j, "aborted", false)};
  if (type == "status_request") return RigStatusRequest{};
  if (type == "status") {
    RigStatus m;
    m.t = num(j, "t");
    m.joints = jointsOf(field(j, "joints"), "/joints");
    m.moving = boolean(j, "moving", false);
    m.queue = intIn(j, "queue", 0, 0, INT32_MAX);
    m.active_id = integer(j, "active_id", -1);
    m.progress = num(j, "progress", 0.0);
    m.estop = boolean(j, "estop", false);
    if (j.contains("faults")) {
      const json& f = j["faults"];
      if (!f.is_array()) bad("/faults", "expects an array of strings");
      for (size_t i = 0; i < f.size(); ++i) {
        if (!f[i].is_string()) bad("/faults/" + std::to_string(i), "expects a string");
        m.faults.push_back(f[i].get<std::string>());
      }
    }
    m.frames = integer(j, "frames", 0);
    m.trajectories = integer(j, "trajectories", 0);
    return m;
  }
  if (type == "frame_request") {
    RigFrameRequest m;
    m.id = integer(j, "id");
    m.encoding = str(j, "encoding", "png");
    if (m.encoding != "png" && m.encoding != "gray8") bad("/encoding", "expects \"png\" or \"gray8\"");
    return m;
  }
  if (type == "frame") {
    RigFrame m;
    m.id = integer(j, "id");
    m.index = integer(j, "index", 0);
    m.stamp_s = num(j, "stamp_s");
    m.t = num(j, "t", m.stamp_s);
    if (!j.contains("width")) bad("/width", "missing");
    if (!j.contains("height")) bad("/height", "missing");
    m.width = intIn(j, "width", 0, 1, 16384);
    m.height = intIn(j, "height", 0, 1, 16384);
    m.encoding = str(j, "encoding");
    if (m.encoding != "png" && m.encoding != "gray8") bad("/encoding", "expects \"png\" or \"gray8\"");
    m.data = str(j, "data");
    return m;
  }
  if (type == "estop") return RigEStop{};
  if (type == "estop_release") return RigEStopRelease{};
  if (type == "fault") return RigFault{str(j, "fault"), str(j, "detail", ""), num(j, "t", 0.0)};
  if (type == "error") return RigError{str(j, "reason")};
  if (type == "sim_set_pose") {
    const json& p = field(j, "pose");
    if (!p.is_object()) bad("/pose", "expects {x, y, theta_deg}");
    try {
      return RigSetObjectPose{Pose2{num(p, "x"), num(p, "y"), degToRad(num(p, "theta_deg", 0.0))}};
    } catch (const InputError& e) {
      bad("/pose" + e.json_path, e.reason);
    }
  }
  bad("/type", "unknown message type '" + type + "'");
}

RigMessage parseRigLine(const std::string& line) {
  json j;
  try {
    j = jsonread::parseText(line, kLine, kRigMaxLineBytes);
  } catch (const InputError& e) {
    bad(e.json_path, "not JSON: " + e.reason);
  }
  return rigFromJson(j);
}

// ---------------------------------------------------------------------------------------------
// base64 (RFC 4648, with padding)

namespace {
const char kB64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
}

std::string base64Encode(const uint8_t* d, size_t n) {
  std::string out;
  out.reserve((n + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < n; i += 3) {
    uint32_t v = uint32_t(d[i]) << 16 | uint32_t(d[i + 1]) << 8 | d[i + 2];
    out += kB64[v >> 18];
    out += kB64[(v >> 12) & 63];
    out += kB64[(v >> 6) & 63];
    out += kB64[v & 63];
  }
  if (i < n) {
    uint32_t v = uint32_t(d[i]) << 16 | (i + 1 < n ? uint32_t(d[i + 1]) << 8 : 0);
    out += kB64[v >> 18];
    out += kB64[(v >> 12) & 63];
    out += i + 1 < n ? kB64[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::vector<uint8_t> base64Decode(const std::string& s) {
  static const auto table = [] {
    std::array<int8_t, 256> t;
    t.fill(-1);
    for (int i = 0; i < 64; ++i) t[uint8_t(kB64[i])] = int8_t(i);
    return t;
  }();
  if (s.size() % 4 != 0) bad("/data", "base64 length is not a multiple of 4");
  std::vector<uint8_t> out;
  out.reserve(s.size() / 4 * 3);
  for (size_t i = 0; i < s.size(); i += 4) {
    int v[4];
    int pad = 0;
    for (int k = 0; k < 4; ++k) {
      char c = s[i + k];
      if (c == '=' && i + 4 == s.size() && k >= 2) {
        v[k] = 0;
        ++pad;
        continue;
      }
      if (pad) bad("/data", "base64 padding in the middle");
      v[k] = table[uint8_t(c)];
      if (v[k] < 0) bad("/data", "character outside the base64 alphabet");
    }
    uint32_t w = uint32_t(v[0]) << 18 | uint32_t(v[1]) << 12 | uint32_t(v[2]) << 6 | uint32_t(v[3]);
    out.push_back(uint8_t(w >> 16));
    if (pad < 2) out.push_back(uint8_t((w >> 8) & 255));
    if (pad < 1) out.push_back(uint8_t(w & 255));
  }
  return out;
}

} // namespace lcnp
