// bench_faults: every rig fault kind × N trials on loopback (a virtual rig in this process with one
// injected fault, the engine on the "rig" backend), printed as the table of docs/reliability.md:
// outcome counts, the reason seen, whether the arm was at rest and said to be, pushes sent on stale
// sensing, and whether the next run reconnected. --check exits 1 when a trial went otherwise.
#include "bench/fault_trials.h"

#include "core/util/error.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>

using namespace lcnp;
using namespace lcnp::faults;

namespace {

std::string cut(std::string s, size_t n) {
  for (char& c : s)
    if (c == '|' || c == '\n') c = '/';
  return s.size() > n ? s.substr(0, n - 1) + "…" : s;
}

// The reason seen most often, without the per-trial numbers (frame indices, ages).
std::string commonReason(const std::vector<TrialResult>& rs) {
  std::map<std::string, int> n;
  for (const TrialResult& r : rs) {
    std::string key = r.reason.empty() ? "(none)" : r.reason;
    if (key.rfind("world fault: ", 0) == 0) key = key.substr(13);
    ++n[key.substr(0, std::min(key.size(), size_t(90)))];
  }
  std::string best;
  int most = 0;
  for (auto& [k, c] : n)
    if (c > most) best = k, most = c;
  return best;
}

} // namespace

int main(int argc, char** argv) {
  int trials = 10;
  bool check = false;
  std::string only;
  TrialSetup setup;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--trials" && i + 1 < argc) trials = std::atoi(argv[++i]);
    else if (a == "--kinds" && i + 1 < argc) only = argv[++i];
    else if (a == "--time-scale" && i + 1 < argc) setup.time_scale = std::atof(argv[++i]);
    else if (a == "--check") check = true;
    else {
      std::fprintf(stderr,
                   "usage: bench_faults [--trials N] [--kinds NAME,NAME] [--time-scale X] [--check]\n"
                   "Every rig fault kind x N trials (default 10) on loopback; prints a Markdown table.\n"
                   "--check: exit 1 unless every trial went as expected.\n");
      return 2;
    }
  }
  if (trials < 1 || trials > 1000) {
    std::fprintf(stderr, "bench_faults: --trials expects 1..1000\n");
    return 2;
  }
  Session s;
  prepareSession(s, setup);
  std::printf("rig faults on loopback: lcnp-rig in-process (%s / %s, time scale %.0f), the engine on the rig backend, "
              "%d trials each (seeds 1..%d), runs of at most %d pushes\n\n",
              setup.scene.c_str(), setup.task.c_str(), setup.time_scale, trials, trials, setup.max_steps);
  std::printf("| fault (`lcnp-rig --fault`) | trials | stopped | carried on | as expected | reason seen (most often) | arm stopped | pushes on stale sensing | reconnected | s/trial |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  int bad = 0, total = 0;
  for (const FaultKind& k : faultKinds()) {
    if (!only.empty() && ("," + only + ",").find("," + k.spec.substr(0, k.spec.find('=')) + ",") == std::string::npos &&
        ("," + only + ",").find("," + k.name + ",") == std::string::npos)
      continue;
    std::vector<TrialResult> rs;
    int stopped = 0, carried = 0, expected = 0, arm = 0, reconn = 0, reconn_n = 0;
    int64_t stale = 0;
    bool stale_kind = false;
    double secs = 0;
    for (int t = 1; t <= trials; ++t) {
      TrialResult r = runTrial(k, t, s, setup);
      rs.push_back(r);
      stopped += r.stopped;
      carried += !r.stopped;
      expected += r.asExpected(k);
      arm += r.arm_stopped;
      if (r.stale_pushes >= 0) stale_kind = true, stale += r.stale_pushes;
      if (r.reconnected >= 0) ++reconn_n, reconn += r.reconnected;
      secs += r.seconds;
      if (!r.asExpected(k)) {
        ++bad;
        std::fprintf(stderr, "%s trial %d not as expected: stopped %d, reason '%s', arm %d, stale pushes %lld, reconnected %d\n",
                     k.name.c_str(), t, int(r.stopped), r.reason.c_str(), int(r.arm_stopped), (long long)r.stale_pushes,
                     r.reconnected);
      }
      ++total;
    }
    const std::string name = k.name + (k.spec.empty() ? " (another RigClient during push 2)" : " (`" + k.spec + "`)");
    std::printf("| %s | %d | %d | %d | %d | %s | %d/%d | %s | %s | %.1f |\n", name.c_str(), trials, stopped, carried, expected,
                cut(commonReason(rs), 100).c_str(), arm, trials, stale_kind ? std::to_string(stale).c_str() : "-",
                reconn_n ? (std::to_string(reconn) + "/" + std::to_string(reconn_n)).c_str() : "- (link stayed up)",
                secs / trials);
    std::fflush(stdout);
  }
  std::printf("\n%d of %d trials as expected\n", total - bad, total);
  std::printf("{\"bench\": \"faults\", \"trials\": %d, \"as_expected\": %d}\n", total, total - bad);
  return check && bad ? 1 : 0;
}
