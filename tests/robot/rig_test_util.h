#pragma once
// Shared by the robot tests: a virtual rig on an ephemeral loopback port, scenes from the library.
#include "core/robot/hardware_world.h"
#include "core/robot/virtual_rig.h"
#include "core/scene/scene_io.h"

#include <chrono>
#include <functional>
#include <memory>
#include <thread>

namespace lcnp::test {

inline Scene libraryScene(const std::string& name) { return loadScene(resolveScenePath(name)); }

/// `camera`: the rig's camera instead of the scene's (e.g. pixelSizeCamera at 5 mm).
inline std::unique_ptr<VirtualRig> startRig(const Scene& s, const std::string& task, uint64_t seed, double time_scale,
                                            RigFaults faults = {}, int port = 0, const SyntheticCamera* camera = nullptr) {
  VirtualRigConfig c = virtualRigConfig(s, task);
  if (camera) c.camera = *camera;
  c.port = port;
  c.seed = seed;
  c.time_scale = time_scale;
  c.faults = faults;
  auto r = std::make_unique<VirtualRig>(c);
  r->start();
  return r;
}

inline HardwareWorldConfig worldConfig(const VirtualRig& rig) {
  HardwareWorldConfig c;
  c.address = rig.address();
  c.connect_timeout_ms = 1500;
  c.reply_timeout_ms = 2000;
  return c;
}

/// Polls `pred` every 5 ms for at most `ms`; true when it held.
inline bool eventually(const std::function<bool()>& pred, int ms) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return pred();
}

inline bool contains(const std::string& s, const std::string& what) { return s.find(what) != std::string::npos; }

} // namespace lcnp::test
