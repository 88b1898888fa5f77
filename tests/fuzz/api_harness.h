#pragma once
// The Api (web/api.h) with one small session, shared by the HTTP and WebSocket targets. Inputs that
// would leave loopback (a rig address), read devices, or ask for hours of work (grid sizes, step
// bounds) are rejected from the corpus: this fuzzes parsing and routing, not the planner's speed.
#include "fuzz_util.h"

#include "core/scene/json_read.h"
#include "web/api.h"

#include <nlohmann/json.hpp>

namespace lcnp::fuzz {

inline bool unsafeForFuzzing(const std::string& in) {
  for (const char* s : {"address", "grid", "max_steps", "\\u", "/dev", "/proc", "/sys", "async", "run"})
    if (in.find(s) != std::string::npos) return true;
  return false;
}

struct ApiHarness {
  web::Api api;
  std::string id;
  ApiHarness() : api(options()) {
    web::Request mk;
    mk.method = "POST";
    mk.path = "/api/sessions";
    mk.body = nlohmann::json{{"scene_id", "open-table"},
                             {"params", {{"grid_nx", 16}, {"grid_ny", 16}, {"grid_nt", 8}, {"max_steps", 3}, {"k", 1}, {"l", 1}}}}
                  .dump();
    web::Response r = api.handle(mk);
    mustHold(r.status == 201, "cannot create the fuzz session: " + r.body);
    id = jsonread::parseText(r.body, "answer")["id"].get<std::string>();
  }
  static web::ServerOptions options() {
    web::ServerOptions o;
    o.max_sessions = 2;
    o.max_steps_per_request = 3;
    o.static_dir = LCNP_WEB_STATIC_DIR;
    return o;
  }
  /// Checks the answer's contract: a status in [200, 600), never 500, and JSON under /api/.
  void check(const web::Request& r, const web::Response& resp) {
    mustHold(resp.status >= 200 && resp.status < 600, "status " + std::to_string(resp.status));
    mustHold(resp.status != 500, r.method + " " + r.path + "?" + r.query + " → 500 " + resp.body);
    if (r.path.rfind("/api", 0) == 0 && resp.content_type == "application/json")
      mustHold(!nlohmann::json::parse(resp.body, nullptr, false).is_discarded(), "not JSON: " + resp.body);
    // Keep one session: others a request created are removed again.
    for (auto& e : api.sessions().list())
      if (e->id != id) api.sessions().remove(e->id);
  }
};

} // namespace lcnp::fuzz
