#pragma once
// The rig protocol (docs/rig-protocol.md): line-delimited JSON over TCP between the engine side
// (HardwareWorld) and a rig (a Puma bridge, or the virtual rig lcnp-rig). One message per line,
// {"type": ..., ...}; joints in radians, times in seconds of the rig's clock, lengths in metres.
// This file is the messages as plain structs and their JSON lines; malformed lines are InputError.
#include "core/arm/trajectory.h"
#include "core/geom/vec2.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace lcnp {

constexpr int kRigProtocolVersion = 1;
constexpr int kRigHeartbeatMs = 200;     // each side sends a heartbeat at least this often
constexpr int kRigLinkTimeoutMs = 1000;  // nothing heard for this long: the link is lost
constexpr int kRigDefaultPort = 7650;
constexpr size_t kRigMaxLineBytes = 8u << 20;  // a longer line is a protocol error
constexpr double kRigMinSpeed = 1e-3;          // joint_command speed lies in [kRigMinSpeed, 1]

/// Both sides open with it: the rig's carries its clock, rate and joints.
struct RigHello {
  int protocol = kRigProtocolVersion;
  std::string name;            // "lcnp-rig", "lcnp"
  std::string role;            // "rig" or "client"
  double rate_hz = 0;          // rig: trajectory controller rate
  double time_scale = 1;       // rig: simulated seconds per wall second (1 on hardware)
  int heartbeat_ms = kRigHeartbeatMs;
  int timeout_ms = kRigLinkTimeoutMs;
  double t = 0;                // sender's clock, s
  std::optional<Joints> joints;
};
struct RigHeartbeat {
  uint64_t seq = 0;
  double t = 0;
};
/// Rest-to-rest joint segments played one after another; the first starts at the rig's queued end.
struct RigTrajectory {
  int64_t id = 0;
  JointTrajectory trajectory;
};
/// One joint-space command (the rig plans the segment with its own rates).
struct RigJointCommand {
  int64_t id = 0;
  Joints target = Joints::Zero();
  Interpolation interp = Interpolation::QLQ;
  double speed = 1.0;
};
struct RigAck {
  int64_t id = 0;
  double duration = 0;  // s of rig time the accepted motion lasts
};
struct RigReject {
  int64_t id = 0;
  std::string reason;
};
/// A trajectory or command finished (aborted = stopped early by e-stop or a lost link).
struct RigDone {
  int64_t id = 0;
  double t = 0;
  bool aborted = false;
};
struct RigStatusRequest {};
struct RigStatus {
  double t = 0;
  Joints joints = Joints::Zero();
  bool moving = false;
  int queue = 0;               // segments waiting after the active one
  int64_t active_id = -1;      // the trajectory being played, -1 none
  double progress = 0;         // of the active trajectory, 0..1
  bool estop = false;
  std::vector<std::string> faults;
  int64_t frames = 0;          // frames served
  int64_t trajectories = 0;    // trajectories accepted
};
struct RigFrameRequest {
  int64_t id = 0;
  std::string encoding = "png";  // "png" or "gray8" (raw row-major bytes)
};
struct RigFrame {
  int64_t id = 0;
  int64_t index = 0;    // the camera's frame counter
  double stamp_s = 0;   // when it was taken, rig clock
  double t = 0;         // when it was sent, rig clock
  int width = 0, height = 0;
  std::string encoding = "png";
  std::string data;     // base64 of the PNG file or the raw bytes
};
struct RigEStop {};
struct RigEStopRelease {};
/// Unsolicited: something went wrong on the rig (a collision, an injected fault).
struct RigFault {
  std::string fault;
  std::string detail;
  double t = 0;
};
/// A line the receiver could not use.
struct RigError {
  std::string reason;
};
/// The virtual rig only: put its simulated object at a pose (tests, resetting a demo).
struct RigSetObjectPose {
  Pose2 pose;
};

using RigMessage = std::variant<RigHello, RigHeartbeat, RigTrajectory, RigJointCommand, RigAck, RigReject, RigDone,
                                RigStatusRequest, RigStatus, RigFrameRequest, RigFrame, RigEStop, RigEStopRelease,
                                RigFault, RigError, RigSetObjectPose>;

/// The "type" string of a message ("hello", "trajectory", ...).
std::string rigMessageType(const RigMessage& m);
nlohmann::json rigToJson(const RigMessage& m);
/// One line, without the newline.
std::string encodeRigLine(const RigMessage& m);
/// Parses one line. Throws InputError (file "rig line", the JSON path, the reason) when it is not
/// JSON (or nests deeper than jsonread::kMaxJsonDepth), has no known type, or a field is missing, of
/// the wrong kind, not finite or out of range; never anything else.
RigMessage parseRigLine(const std::string& line);
RigMessage rigFromJson(const nlohmann::json& j);

std::string base64Encode(const uint8_t* data, size_t n);
/// Throws InputError on a character outside the alphabet or a bad length.
std::vector<uint8_t> base64Decode(const std::string& s);

} // namespace lcnp
