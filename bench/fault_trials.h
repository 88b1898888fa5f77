#pragma once
// Rig fault trials on loopback: a virtual rig with one injected fault, a Session on the "rig"
// backend running a task through it, and what came of it — did the run stop with the reason, is
// the arm at rest and does the message say so, were pushes sent on stale sensing, does the next run
// reconnect when the rig is back. Shared by bench_faults (the table in docs/reliability.md) and the
// bounded ctest (tests/robot/test_rig_faults.cpp).
#include "core/robot/rig_client.h"
#include "core/robot/virtual_rig.h"
#include "core/scene/scene_io.h"
#include "core/session/session.h"

#include <atomic>
#include <chrono>
#include <functional>
#include <string>
#include <thread>
#include <vector>

namespace lcnp::faults {

struct FaultKind {
  std::string name;            // the table's row
  std::string spec;            // as lcnp-rig --fault spells it
  RigFaults faults;
  bool second_client = false;  // another client tries to take the rig during push 2
  // what should happen
  bool stops = true;           // the run stops with a world fault (else it carries on)
  std::string reason;          // a part of the run's failure (stops) or of the intruder's refusal
  bool link_drops = false;     // the link goes down: the next run must reconnect
  bool stale = false;          // sensing goes stale: no push may follow
};

inline std::vector<FaultKind> faultKinds() {
  std::vector<FaultKind> v;
  auto add = [&](std::string name, std::string spec, bool stops, std::string reason, bool drops, bool stale,
                 bool second = false) {
    FaultKind k;
    k.name = std::move(name);
    k.spec = spec;
    if (!spec.empty()) parseRigFault(spec, k.faults);
    k.stops = stops;
    k.reason = std::move(reason);
    k.link_drops = drops;
    k.stale = stale;
    k.second_client = second;
    v.push_back(k);
  };
  add("link drop mid-push", "drop-link-after-pushes=2", true, "rig link lost mid-push", true, false);
  add("delay 100 ms", "delay-ms=100", false, "", false, false);
  add("delay 700 ms", "delay-ms=700", true, "stale camera frame", false, true);
  add("stale frames", "stale-frames-after=3", true, "stale camera frame", false, true);
  add("rejected command", "reject-command=2", true, "the rig rejected the push", false, false);
  add("rig restarted mid-run", "restart-after-pushes=2", true, "rig link lost mid-push", true, false);
  add("garbage lines", "garbage-after-pushes=2", false, "", false, false);
  add("oversized line", "oversized-line-after-pushes=2", true, "a line over 8 MiB", true, false);
  add("second client", "", false, "busy", false, false, true);
  return v;
}

constexpr int kGarbageLines = 7;  // what garbage-after-pushes sends (virtual_rig.cpp)

struct TrialResult {
  bool stopped = false;        // a world fault ended the run
  std::string reason;          // the run's failure, or the intruder's refusal (second client)
  bool reason_ok = false;      // the expected reason was seen
  bool arm_stopped = false;    // the rig's arm is at rest after the run and the message says so
  int64_t stale_pushes = -1;   // pushes accepted after sensing went stale (-1: not a stale fault)
  int reconnected = -1;        // 1 the next run connected and pushed, 0 it did not, -1 not a link fault
  int64_t lines_refused = -1;  // garbage: the lines the engine answered with `error` (-1: not garbage)
  double seconds = 0;
  bool asExpected(const FaultKind& k) const {
    return stopped == k.stops && reason_ok && arm_stopped && (stale_pushes <= 0) && (reconnected != 0) &&
           (lines_refused < 0 || lines_refused >= kGarbageLines);
  }
};

/// Does the run's message say what the arm did?
inline bool saysArmState(const std::string& why) {
  for (const char* s : {"the arm was stopped", "the rig stops the arm", "nothing moved", "no push is sent", "no push was"})
    if (why.find(s) != std::string::npos) return true;
  return false;
}

inline bool eventually(const std::function<bool()>& pred, int ms) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return pred();
}

struct TrialSetup {
  std::string scene = "open-table";
  std::string task = "l-translate";
  double time_scale = 200;
  int max_steps = 8;           // the faults fire by push 3; the rest only costs time
};

/// One trial of `k` with `seed`. `s` is reused across trials (its C-space and controllers stay).
inline TrialResult runTrial(const FaultKind& k, int seed, Session& s, const TrialSetup& setup = {}) {
  const auto t0 = std::chrono::steady_clock::now();
  const Scene scene = loadScene(resolveScenePath(setup.scene));
  VirtualRigConfig c = virtualRigConfig(scene, setup.task);
  c.port = 0;
  c.seed = uint64_t(seed);
  c.time_scale = setup.time_scale;
  c.faults = k.faults;
  auto rig = std::make_unique<VirtualRig>(c);
  rig->start();

  s.setParam("seed", seed);
  s.setParam("max_steps", setup.max_steps);
  s.setBackend("rig", {{"address", rig->address()}});
  s.reset();

  TrialResult r;
  std::atomic<bool> done{false};
  std::string refusal;
  std::thread intruder;
  if (k.second_client) {
    intruder = std::thread([&] {
      if (!eventually([&] { return done.load() || rig->trajectoriesAccepted() >= 2; }, 30000) || done) return;
      RigClient other("127.0.0.1", rig->port());
      auto e = other.connect(1000);
      refusal = e ? *e : "accepted (a second client took the rig)";
    });
  }
  RunMetrics m = s.run();
  done = true;
  if (intruder.joinable()) intruder.join();

  r.stopped = !m.success && m.failure.rfind("world fault: ", 0) == 0;
  r.reason = k.second_client ? refusal : m.failure;
  r.reason_ok = k.reason.empty() ? !r.stopped : r.reason.find(k.reason) != std::string::npos;
  const bool at_rest = eventually([&] { return !rig->moving(); }, 1500);
  r.arm_stopped = at_rest && (!r.stopped || saysArmState(m.failure));
  if (k.faults.garbage_after_pushes >= 0) {
    r.lines_refused = rig->errorsFromClient();
    if (!r.stopped) r.reason = std::to_string(r.lines_refused) + " garbage lines answered with error; " + m.failure;
  }
  if (k.stale) {
    const int64_t accepted = rig->trajectoriesAccepted();
    // the 700 ms delay makes every frame stale on arrival; a frozen camera from its first repeat
    r.stale_pushes = k.faults.delay_ms > 0 ? accepted
                                          : (rig->trajectoriesAtFirstStaleFrame() < 0 ? 0 : accepted - rig->trajectoriesAtFirstStaleFrame());
  }
  if (k.link_drops) {
    // the rig is back (a restart reopens its port after restart_ms): a new run connects and pushes
    const int64_t conns = rig->connections(), pushed = rig->trajectoriesAccepted();
    s.reset();
    bool ok = false;
    for (int i = 0; i < 3 && !ok; ++i) {
      try {
        s.step();
      } catch (const std::exception&) {
      }
      ok = rig->connections() > conns && rig->trajectoriesAccepted() > pushed;
    }
    r.reconnected = ok ? 1 : 0;
  }
  s.reset();
  rig->stop();
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

/// A session ready for trials: the task selected, quick settings, the C-space built once.
inline void prepareSession(Session& s, const TrialSetup& setup = {}) {
  s.loadScene(setup.scene);
  s.selectTask(setup.task);
  s.setParams({{"grid_nx", 64}, {"grid_ny", 64}, {"grid_nt", 36}, {"push_levels", 1}, {"k", 2}, {"l", 3}});
}

} // namespace lcnp::faults
