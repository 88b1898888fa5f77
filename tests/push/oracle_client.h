#pragma once
// Talks to the independent push oracle (shared/oracles/push/push_oracle, Python): one batch call with
// a JSON list of requests on stdin, the list of answers on stdout.
#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <string>
#include <sys/stat.h>
#include <unistd.h>

namespace lcnp::test {

inline std::string oraclePath() { return std::string(LCNP_SHARED_DIR) + "/oracles/push/push_oracle"; }

/// Why the oracle cannot run here (empty when it can): only a missing /usr/bin/python3 skips.
inline std::string pythonMissing() {
  struct stat st;
  if (stat("/usr/bin/python3", &st) != 0) return "/usr/bin/python3 is absent: the push oracle cannot run";
  return "";
}
inline bool oracleFound() {
  struct stat st;
  return stat(oraclePath().c_str(), &st) == 0;
}

/// Runs the oracle on a list of requests; returns its list of answers (throws on failure).
inline nlohmann::json runOracle(const nlohmann::json& requests) {
  char tmpl[] = "/tmp/lcnp_push_oracle_XXXXXX";
  const int fd = mkstemp(tmpl);
  if (fd < 0) throw std::runtime_error("mkstemp failed");
  close(fd);
  {
    std::ofstream f(tmpl);
    f << requests.dump();
  }
  const std::string cmd = "/usr/bin/python3 '" + std::string(LCNP_SHARED_DIR) + "/oracles/push/push_oracle.py' < " + tmpl;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) throw std::runtime_error("popen failed");
  std::string out;
  char buf[65536];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  pclose(p);
  std::remove(tmpl);
  return nlohmann::json::parse(out);
}

} // namespace lcnp::test
