// A bounded, seeded fuzz of the request handling (no sockets): random methods, paths, queries and
// bodies (mutated valid commands and scenes) into Api::handle. It must always answer with a status
// in [200, 600) and, under /api/, a JSON body; never throw or crash (run under ASan in CI).
#include "web/api.h"

#include "core/util/files.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <random>

using nlohmann::json;

TEST(ApiFuzz, RandomRequestsAlwaysGetAnAnswer) {
  lcnp::web::ServerOptions o;
  o.max_sessions = 3;
  o.static_dir = std::string(LCNP_TEST_ASSETS);  // any directory: only its answers' shape matters
  lcnp::web::Api api(o);
  lcnp::web::Request mk;
  mk.method = "POST";
  mk.path = "/api/sessions";
  mk.body = json{{"scene_id", "open-table"}, {"params", {{"grid_nx", 32}, {"grid_ny", 32}, {"grid_nt", 12}}}}.dump();
  const lcnp::web::Response created = api.handle(mk);
  ASSERT_EQ(created.status, 201) << created.body;
  const std::string id = json::parse(created.body)["id"];

  const std::string scene = lcnp::readFile(std::string(LCNP_TEST_ASSETS) + "/environments/gap.json");
  const std::vector<std::string> seeds = {
      R"({"cmd": "plan"})", R"({"cmd": "step"})", R"({"cmd": "set_param", "name": "k", "value": 3})",
      R"({"cmd": "set_start", "x": 0.1, "y": 0.1, "theta_deg": 0})", R"({"n": 2})",
      R"({"cmd": "move_obstacle", "id": "x", "dx": 0.01})", R"({"scene_id": "gap"})", "{\"scene\": " + scene + "}",
      R"({"cmd": "load", "path": "gap"})", "{\"cmd\": \"load\", \"scene\": " + scene + "}",
      R"({"name": "sim", "options": {"address": "127.0.0.1:7650"}})", R"({"name": "rig", "options": {"address": 5}})",
      R"({"cmd": "estop"})", R"({"cmd": "backend_status"})", R"({"cmd": "set_backend", "name": "sim"})",
      "[]", "null", "", "{\"a\":"};
  const std::vector<std::string> methods = {"GET", "POST", "DELETE", "PUT", "HEAD", "PATCH", ""};
  const std::vector<std::string> paths = {
      "/api/health", "/api/scenes", "/api/sessions", "/api/sessions/" + id, "/api/sessions/" + id + "/command",
      "/api/sessions/" + id + "/step", "/api/sessions/" + id + "/plan", "/api/sessions/" + id + "/state",
      "/api/sessions/" + id + "/slice", "/api/sessions/" + id + "/log", "/api/sessions/" + id + "/context",
      "/api/sessions/" + id + "/scene", "/api/sessions/" + id + "/reset", "/api/sessions/zzz/state", "/api/",
      "/api", "/../x", "/", "/index.html", "/api//sessions//", "/api/sessions/" + id + "/ws",
      "/api/sessions/" + id + "/facets", "/api/sessions/" + id + "/backend", "/api/sessions/" + id + "/estop",
      "/api/sessions/" + id + "/camera", "/api/sessions/" + id + "/camera.png", "/api/sessions/" + id + "/next_segment"};
  const std::vector<std::string> queries = {"", "theta_deg=45", "theta_deg=nan", "theta_deg=1e400", "format=json",
                                            "format=png&theta_deg=-720", "scene=1", "token", "%zz=%", "a=b&&&c",
                                            "cell=1,2,3", "cell=-5,0,99999999999", "cell=,,", "detect=0", "detect=x",
                                            "x=0.1&y=0.1&theta_deg=10", "x=nan&y=1"};
  std::mt19937 rng(12345);
  auto pick = [&](const auto& v) -> const auto& { return v[std::uniform_int_distribution<size_t>(0, v.size() - 1)(rng)]; };
  for (int iter = 0; iter < 1500; ++iter) {
    lcnp::web::Request r;
    r.method = pick(methods);
    r.path = pick(paths);
    r.query = pick(queries);
    r.body = pick(seeds);
    // mutate: flip, insert or delete a few bytes
    const int edits = std::uniform_int_distribution<int>(0, 3)(rng);
    for (int e = 0; e < edits && !r.body.empty(); ++e) {
      const size_t at = std::uniform_int_distribution<size_t>(0, r.body.size() - 1)(rng);
      switch (rng() % 3) {
        case 0: r.body[at] = char(rng() % 256); break;
        case 1: r.body.insert(at, 1, "{}[]\",:0-e\\"[rng() % 11]); break;
        default: r.body.erase(at, 1);
      }
    }
    const lcnp::web::Response resp = api.handle(r);
    ASSERT_GE(resp.status, 200) << r.method << " " << r.path;
    ASSERT_LT(resp.status, 600);
    EXPECT_NE(resp.status, 500) << r.method << " " << r.path << "?" << r.query << " " << r.body << " → " << resp.body;
    if (r.path.rfind("/api", 0) == 0 && resp.content_type == "application/json") {
      EXPECT_FALSE(json::parse(resp.body, nullptr, false).is_discarded()) << resp.body;
    }
  }
  EXPECT_LE(api.sessions().size(), 3u);
}
