// The REST API over real HTTP on 127.0.0.1 (ephemeral port): each route's happy path and each error
// class of docs/web-api.md.
#include "tests/web/http_client.h"
#include "web/server.h"

#include "core/util/error.h"
#include "core/util/files.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <set>
#include <sstream>
#include <thread>

using nlohmann::json;
using webtest::HttpClient;
using webtest::HttpResult;
namespace fs = std::filesystem;

namespace {

// Coarse, quick settings so a plan and a few steps take milliseconds.
const json kQuick = {{"grid_nx", 64}, {"grid_ny", 64}, {"grid_nt", 36}, {"push_levels", 1}, {"k", 2}, {"l", 3}};

// A static root with the client's index and, beside it, a file that must never be served.
fs::path makeStaticRoot() {
  fs::path base = fs::temp_directory_path() / ("lcnp_web_test_" + std::to_string(::getpid()));
  fs::create_directories(base / "static");
  lcnp::writeFileAtomic((base / "static" / "index.html").string(), "<!doctype html><title>LCNP</title>");
  lcnp::writeFileAtomic((base / "static" / "app.js").string(), "export const x = 1;\n");
  lcnp::writeFileAtomic((base / "secret.txt").string(), "SECRET");
  return base;
}

class Api : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = makeStaticRoot();
    lcnp::web::ServerOptions o;
    o.port = 0;
    o.static_dir = (root_ / "static").string();
    o.max_sessions = 8;
    o.token = kToken;  // as `lcnp serve` runs by default: every /api request carries it
    server_ = new lcnp::web::Server(o);
    server_->start();
  }
  static void TearDownTestSuite() {
    delete server_;
    server_ = nullptr;
    std::error_code ec;
    fs::remove_all(root_, ec);
  }
  void SetUp() override { http_.setHeader("Authorization", std::string("Bearer ") + kToken); }
  void TearDown() override {
    // Each test leaves no sessions behind (the cap test depends on it).
    for (auto& e : server_->api().sessions().list()) server_->api().sessions().remove(e->id);
  }

  HttpResult get(const std::string& path) { return http_.request("GET", path); }
  HttpResult post(const std::string& path, const std::string& body) { return http_.request("POST", path, body); }
  static json body(const HttpResult& r) { return json::parse(r.body); }

  std::string createNamed(const std::string& name = "peg-in-hole") {
    HttpResult r = post("/api/sessions", json{{"scene_id", name}, {"params", kQuick}}.dump());
    EXPECT_EQ(r.status, 201) << r.body;
    return r.status == 201 ? body(r)["id"].get<std::string>() : "";
  }

  static lcnp::web::Server* server_;
  static fs::path root_;
  static constexpr const char* kToken = "api-test-token";
  HttpClient http_{server_->port()};
};
lcnp::web::Server* Api::server_ = nullptr;
fs::path Api::root_;

json librarySceneJson(const std::string& name) {
  return json::parse(lcnp::readFile(std::string(LCNP_TEST_ASSETS) + "/environments/" + name + ".json"));
}

} // namespace

TEST_F(Api, HealthAndScenes) {
  HttpResult h = get("/api/health");
  ASSERT_EQ(h.status, 200);
  EXPECT_EQ(h.headers["content-type"], "application/json");
  EXPECT_TRUE(body(h)["ok"].get<bool>());
  HttpResult s = get("/api/scenes");
  ASSERT_EQ(s.status, 200);
  const json names = body(s)["scenes"];
  ASSERT_TRUE(names.is_array());
  EXPECT_NE(std::find(names.begin(), names.end(), "peg-in-hole"), names.end());
}

TEST_F(Api, CreateFromLibraryNameAndInlineSceneListAndDelete) {
  const std::string a = createNamed();
  HttpResult r = post("/api/sessions", json{{"scene", librarySceneJson("wall-slide")}, {"params", kQuick}}.dump());
  ASSERT_EQ(r.status, 201) << r.body;
  const std::string b = body(r)["id"];
  EXPECT_NE(a, b);
  EXPECT_EQ(body(r)["scene"], librarySceneJson("wall-slide")["name"]);
  json list = body(get("/api/sessions"))["sessions"];
  ASSERT_EQ(list.size(), 2u);
  HttpResult one = get("/api/sessions/" + a);
  ASSERT_EQ(one.status, 200);
  EXPECT_EQ(body(one)["id"], a);
  EXPECT_EQ(http_.request("DELETE", "/api/sessions/" + a).status, 200);
  EXPECT_EQ(get("/api/sessions/" + a + "/state").status, 404);
  EXPECT_EQ(body(get("/api/sessions"))["sessions"].size(), 1u);
}

TEST_F(Api, PlanStepStateChangesAndLogParses) {
  const std::string id = createNamed();
  const std::string base = "/api/sessions/" + id;
  json s0 = body(get(base + "/state"));
  EXPECT_TRUE(s0["path"].is_null());
  EXPECT_TRUE(s0["run"].is_null());

  HttpResult p = post(base + "/plan", "");
  ASSERT_EQ(p.status, 200) << p.body;
  EXPECT_TRUE(body(p)["found"].get<bool>());
  EXPECT_GE(body(p)["waypoints"].size(), 2u);

  HttpResult st = post(base + "/step", R"({"n": 3})");
  ASSERT_EQ(st.status, 200) << st.body;
  EXPECT_EQ(body(st)["steps"], 3);
  EXPECT_EQ(body(st)["records"].size(), 3u);

  json s1 = body(get(base + "/state"));
  ASSERT_TRUE(s1["run"].is_object());
  EXPECT_GT(s1["version"].get<uint64_t>(), s0["version"].get<uint64_t>());
  for (const char* k : {"true", "sensed", "cell", "context", "context_bits", "controller", "segment", "target", "push", "metrics"})
    EXPECT_TRUE(s1["run"].contains(k)) << k;
  EXPECT_EQ(s1["run"]["trail"].size(), 4u);  // the start and three pushes

  HttpResult log = get(base + "/log");
  ASSERT_EQ(log.status, 200);
  std::istringstream lines(log.body);
  std::string line;
  int n = 0;
  while (std::getline(lines, line)) {
    if (line.empty()) continue;
    json rec = json::parse(line);  // throws (fails the test) on a bad line
    EXPECT_EQ(rec["cycle"], n + 1);
    ++n;
  }
  EXPECT_EQ(n, 3);

  EXPECT_EQ(post(base + "/reset", "").status, 200);
  EXPECT_TRUE(body(get(base + "/state"))["run"].is_null());
}

TEST_F(Api, CommandRouteRunsSessionCommands) {
  const std::string id = createNamed();
  const std::string base = "/api/sessions/" + id;
  HttpResult r = post(base + "/command", R"({"cmd": "set_param", "name": "k", "value": 3})");
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(body(get(base + "/state"))["params"]["k"], 3);
  HttpResult bad = post(base + "/command", R"({"cmd": "set_param", "name": "k", "value": 0})");
  EXPECT_EQ(bad.status, 400);
  EXPECT_FALSE(body(bad)["error"].get<std::string>().empty());
  EXPECT_EQ(post(base + "/command", R"({"cmd": "no_such_command"})").status, 400);
  // A remote client may load library scenes by name, never an arbitrary server file.
  EXPECT_EQ(post(base + "/command", R"({"cmd": "load", "path": "/etc/passwd"})").status, 404);
  EXPECT_EQ(post(base + "/command", R"({"cmd": "load", "path": "gap"})").status, 200);
  EXPECT_EQ(body(get(base + "/scene"))["scene"]["name"], librarySceneJson("gap")["name"]);
}

// The profile contract with the browser client: params lists the profiles and names the current one,
// {"cmd": "profile"} applies one (400 naming the known ones otherwise), the state names it.
TEST_F(Api, ProfilesAreListedAppliedAndNamed) {
  const std::string id = createNamed();
  const std::string base = "/api/sessions/" + id;
  HttpResult p = post(base + "/command", R"({"cmd": "params"})");
  ASSERT_EQ(p.status, 200) << p.body;
  json pj = body(p);
  EXPECT_EQ(pj["profile"], "default");
  ASSERT_TRUE(pj["profiles"].is_array());
  std::set<std::string> names;
  for (const json& x : pj["profiles"]) {
    names.insert(x["name"].get<std::string>());
    EXPECT_TRUE(x["help"].is_string() && x["values"].is_object()) << x;
  }
  EXPECT_EQ(names, (std::set<std::string>{"default", "thesis", "calibrated"}));
  HttpResult ok = post(base + "/command", R"({"cmd": "profile", "name": "thesis"})");
  ASSERT_EQ(ok.status, 200) << ok.body;
  EXPECT_EQ(body(get(base + "/state"))["profile"], "thesis");
  EXPECT_EQ(body(get(base + "/state"))["params"]["push_levels"], 1);
  HttpResult bad = post(base + "/command", R"({"cmd": "profile", "name": "bogus"})");
  EXPECT_EQ(bad.status, 400);
  EXPECT_NE(bad.body.find("default, thesis, calibrated"), std::string::npos) << bad.body;
  EXPECT_EQ(body(get(base + "/state"))["profile"], "thesis");
}

TEST_F(Api, RunIsAsynchronousAndFinishes) {
  const std::string id = createNamed();
  const std::string base = "/api/sessions/" + id;
  ASSERT_EQ(post(base + "/plan", "").status, 200);
  HttpResult r = post(base + "/run", "");
  ASSERT_EQ(r.status, 202) << r.body;
  std::string status;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < 600 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(20); ++i) {
    status = body(get(base + "/state"))["status"];
    if (status == "succeeded" || status == "failed") break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_TRUE(status == "succeeded" || status == "failed") << status;
  EXPECT_EQ(get(base + "/log").status, 200);
}

TEST_F(Api, NextSegmentFollowsTheNominalPath) {
  const std::string id = createNamed();
  const std::string base = "/api/sessions/" + id;
  EXPECT_EQ(get(base + "/next_segment?x=0.1&y=0.1").status, 409);  // no path yet
  json plan = body(post(base + "/plan", ""));
  ASSERT_TRUE(plan["found"].get<bool>());
  const json w = plan["waypoints"];
  ASSERT_GE(w.size(), 3u);
  auto at = [&](double x, double y, double t) {
    char q[160];
    std::snprintf(q, sizeof q, "/next_segment?x=%.6f&y=%.6f&theta_deg=%.3f", x, y, t);
    HttpResult r = get(base + q);
    EXPECT_EQ(r.status, 200) << r.body;
    return body(r);
  };
  json s0 = at(w[0][0], w[0][1], w[0][2]);  // at the start: the first segment
  EXPECT_EQ(s0["segment"], 0);
  EXPECT_TRUE(s0["on_path"].get<bool>());
  EXPECT_NEAR(s0["to"]["x"].get<double>(), w[1][0].get<double>(), 1e-9);
  // Just past the first turn, towards the second waypoint: the second segment.
  const double mx = 0.75 * w[1][0].get<double>() + 0.25 * w[2][0].get<double>();
  const double my = 0.75 * w[1][1].get<double>() + 0.25 * w[2][1].get<double>();
  json s1 = at(mx, my, w[1][2]);
  EXPECT_EQ(s1["segment"], 1) << s1.dump();
  json goal = at(w.back()[0], w.back()[1], w.back()[2]);
  EXPECT_TRUE(goal["at_goal"].get<bool>());
  EXPECT_EQ(get(base + "/next_segment?x=abc&y=0").status, 400);
  EXPECT_EQ(get(base + "/next_segment?x=5&y=5").status, 400);  // outside the workspace
}

TEST_F(Api, SceneDrawingAndSlicePngAndJson) {
  const std::string id = createNamed();
  const std::string base = "/api/sessions/" + id;
  json sc = body(get(base + "/scene"));
  EXPECT_EQ(sc["scene"]["name"], librarySceneJson("peg-in-hole")["name"]);
  ASSERT_TRUE(sc["drawing"]["shapes"].is_array());
  EXPECT_FALSE(sc["drawing"]["shapes"].empty());
  EXPECT_TRUE(sc["palette"].is_object());

  EXPECT_EQ(get(base + "/slice?theta_deg=0").status, 409);  // no C-space yet
  ASSERT_EQ(post(base + "/build_cspace", "").status, 200);
  HttpResult png = get(base + "/slice?theta_deg=30&format=png");
  ASSERT_EQ(png.status, 200);
  EXPECT_EQ(png.headers["content-type"], "image/png");
  ASSERT_GE(png.body.size(), 8u);
  EXPECT_EQ(png.body.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  HttpResult js = get(base + "/slice?theta_deg=90&format=json");
  ASSERT_EQ(js.status, 200);
  json sl = body(js);
  EXPECT_EQ(sl["k"], 9);  // 90° of 36 slices of 10°
  EXPECT_EQ(get(base + "/slice?theta_deg=abc").status, 400);
  EXPECT_EQ(get(base + "/slice?format=gif").status, 400);
}

TEST_F(Api, MalformedJsonAndWrongTypesAre400) {
  HttpResult r = post("/api/sessions", "{\"scene_id\": ");
  EXPECT_EQ(r.status, 400);
  EXPECT_NE(body(r)["error"].get<std::string>().find("malformed JSON"), std::string::npos);
  EXPECT_EQ(post("/api/sessions", "[1, 2]").status, 400);
  EXPECT_EQ(post("/api/sessions", R"({"scene_id": 5})").status, 400);
  EXPECT_EQ(post("/api/sessions", R"({"scene": "peg"})").status, 400);
  EXPECT_EQ(post("/api/sessions", R"({})").status, 400);
  EXPECT_EQ(post("/api/sessions", R"({"scene_id": "no-such-scene"})").status, 404);
  json bad_scene = librarySceneJson("peg-in-hole");
  bad_scene["workspace"] = "wide";
  HttpResult bs = post("/api/sessions", json{{"scene", bad_scene}}.dump());
  EXPECT_EQ(bs.status, 400);
  EXPECT_NE(body(bs)["error"].get<std::string>().find("workspace"), std::string::npos) << bs.body;
  const std::string id = createNamed();
  EXPECT_EQ(post("/api/sessions/" + id + "/step", R"({"n": "three"})").status, 400);
  EXPECT_EQ(post("/api/sessions/" + id + "/step", R"({"n": 0})").status, 400);
  EXPECT_EQ(post("/api/sessions/" + id + "/command", R"({"cmd": 7})").status, 400);
  EXPECT_EQ(post("/api/sessions/" + id + "/command", R"({"cmd": "set_start", "x": "a"})").status, 400);
  EXPECT_EQ(get("/api/health").status, 200);  // still serving
}

TEST_F(Api, UnknownSessionRouteAndMethod) {
  EXPECT_EQ(get("/api/sessions/nope/state").status, 404);
  EXPECT_EQ(post("/api/sessions/nope/plan", "").status, 404);
  EXPECT_EQ(get("/api/nothing").status, 404);
  const std::string id = createNamed();
  EXPECT_EQ(get("/api/sessions/" + id + "/nothing").status, 404);
  HttpResult m = http_.request("PUT", "/api/health", "{}");
  EXPECT_EQ(m.status, 405);
  EXPECT_EQ(m.headers["allow"], "GET");
  EXPECT_EQ(get("/api/sessions/" + id + "/plan").status, 405);
  EXPECT_EQ(http_.request("DELETE", "/api/sessions").status, 405);
  EXPECT_EQ(get("/no-such-file.js").status, 404);
}

TEST_F(Api, OversizedBodyIs413) {
  const std::string big = "{\"scene_id\": \"" + std::string((1 << 20) + 1000, 'a') + "\"}";
  HttpResult r = post("/api/sessions", big);
  EXPECT_EQ(r.status, 413);
  EXPECT_TRUE(body(r).contains("error"));
  HttpClient fresh(server_->port());
  EXPECT_EQ(fresh.request("GET", "/api/health", "", {{"Authorization", std::string("Bearer ") + kToken}}).status, 200);
}

TEST_F(Api, TooManySessionsIs429) {
  std::vector<std::string> ids;
  for (size_t i = 0; i < server_->api().sessions().capacity(); ++i) ids.push_back(createNamed("open-table"));
  HttpResult r = post("/api/sessions", R"({"scene_id": "open-table"})");
  EXPECT_EQ(r.status, 429);
  EXPECT_TRUE(body(r).contains("error"));
  EXPECT_EQ(http_.request("DELETE", "/api/sessions/" + ids[0]).status, 200);
  EXPECT_EQ(post("/api/sessions", R"({"scene_id": "open-table"})").status, 201);
}

TEST_F(Api, StaticFilesAndPathTraversalRefused) {
  HttpResult idx = get("/");
  ASSERT_EQ(idx.status, 200);
  EXPECT_NE(idx.body.find("<title>LCNP</title>"), std::string::npos);
  EXPECT_EQ(idx.headers["content-type"], "text/html; charset=utf-8");
  HttpResult js = get("/app.js");
  EXPECT_EQ(js.status, 200);
  EXPECT_EQ(js.headers["content-type"], "text/javascript; charset=utf-8");
  // Raw requests, so no client normalises the dots away.
  for (const char* target : {"/../secret.txt", "/%2e%2e/secret.txt", "/static/../../secret.txt", "/..%2fsecret.txt",
                             "/a/../../secret.txt"}) {
    HttpClient raw(server_->port());
    HttpResult r = raw.raw(std::string("GET ") + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n");
    EXPECT_TRUE(r.status == 403 || r.status == 404 || r.status == 400) << target << " " << r.status;
    EXPECT_EQ(r.body.find("SECRET"), std::string::npos) << target;
  }
}

TEST_F(Api, TwoSessionsAreIsolated) {
  const std::string a = createNamed(), b = createNamed();
  ASSERT_EQ(post("/api/sessions/" + a + "/command", R"({"cmd": "set_param", "name": "k", "value": 5})").status, 200);
  ASSERT_EQ(post("/api/sessions/" + a + "/plan", "").status, 200);
  ASSERT_EQ(post("/api/sessions/" + a + "/step", R"({"n": 2})").status, 200);
  ASSERT_EQ(post("/api/sessions/" + a + "/command", R"({"cmd": "remove_obstacle", "id": ")" +
                     body(get("/api/sessions/" + a + "/scene"))["scene"]["obstacles"][0]["id"].get<std::string>() + "\"}").status,
            200);
  json sa = body(get("/api/sessions/" + a + "/state?scene=1")), sb = body(get("/api/sessions/" + b + "/state?scene=1"));
  EXPECT_EQ(sa["params"]["k"], 5);
  EXPECT_EQ(sb["params"]["k"], 2);
  EXPECT_TRUE(sb["path"].is_null());
  EXPECT_TRUE(sb["run"].is_null());
  EXPECT_EQ(sb["scene"]["obstacles"].size(), sa["scene"]["obstacles"].size() + 1);
}

TEST_F(Api, LoadFigureStateGets) {
  const std::string id = createNamed();
  const std::string target = "/api/sessions/" + id + "/state";
  ASSERT_EQ(post("/api/sessions/" + id + "/plan", "").status, 200);
  const int kMax = 20000;
  int made = 0, ok = 0;
  const auto t0 = std::chrono::steady_clock::now();
  double secs = 0;
  while (made < kMax && secs < 3.0) {
    ++made;
    if (http_.request("GET", target).status == 200) ++ok;
    secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  const double rps = ok / std::max(secs, 1e-9);
  std::printf("[ load ] %d state GETs (keep-alive, one client) in %.2f s: %.0f requests/s\n", ok, secs, rps);
  RecordProperty("state_gets_per_s", int(rps));
  EXPECT_EQ(ok, made);
  EXPECT_GT(rps, 200.0);  // loose: the target is ≥ 2,000/s on the 2-core machine
}

TEST_F(Api, EightSessionsRunAtOnceWithoutErrors) {
  std::vector<std::string> ids;
  const std::vector<std::string> scenes = {"peg-in-hole", "wall-slide", "gap", "open-table"};
  for (int i = 0; i < 8; ++i) ids.push_back(createNamed(scenes[i % scenes.size()]));
  for (const auto& id : ids) ASSERT_EQ(post("/api/sessions/" + id + "/plan", "").status, 200);
  for (const auto& id : ids) ASSERT_EQ(post("/api/sessions/" + id + "/run", "").status, 202);
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::string> status(ids.size());
  bool all_done = false;
  while (!all_done && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60)) {
    all_done = true;
    for (size_t i = 0; i < ids.size(); ++i) {
      HttpResult r = get("/api/sessions/" + ids[i] + "/state");
      ASSERT_EQ(r.status, 200);
      status[i] = body(r)["status"];
      ASSERT_NE(status[i], "error") << body(r)["message"];
      if (status[i] != "succeeded" && status[i] != "failed") all_done = false;
    }
    if (!all_done) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  EXPECT_TRUE(all_done);
  int ok = 0;
  for (const auto& s : status) ok += s == "succeeded";
  std::printf("[ load ] 8 concurrent runs: %d succeeded in %.2f s\n", ok,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  for (const auto& id : ids) EXPECT_EQ(get("/api/sessions/" + id + "/log").status, 200);
}

// ---- a token-protected server ----

TEST(ApiToken, RequiredWhenSetAndNonLoopbackNeedsOne) {
  lcnp::web::ServerOptions open;
  open.bind = "0.0.0.0";
  open.port = 0;
  EXPECT_THROW({ lcnp::web::Server s(open); }, lcnp::InputError);

  lcnp::web::ServerOptions o;
  o.port = 0;
  o.token = "s3cret";
  lcnp::web::Server server(o);
  server.start();
  HttpClient c(server.port());
  HttpResult no = c.request("GET", "/api/health");
  EXPECT_EQ(no.status, 401);
  EXPECT_TRUE(json::parse(no.body).contains("error"));
  EXPECT_EQ(c.request("GET", "/api/health", "", {{"Authorization", "Bearer wrong"}}).status, 401);
  EXPECT_EQ(c.request("GET", "/api/health?token=s3cre").status, 401);
  EXPECT_EQ(c.request("GET", "/api/health", "", {{"Authorization", "Bearer s3cret"}}).status, 200);
  EXPECT_EQ(c.request("GET", "/api/health", "", {{"X-LCNP-Token", "s3cret"}}).status, 200);
  // A token in the query string is only for the WebSocket upgrade (it would leak into logs and history).
  EXPECT_EQ(c.request("GET", "/api/health?token=s3cret").status, 401);
  EXPECT_EQ(c.request("POST", "/api/sessions", R"({"scene_id": "gap"})").status, 401);
  EXPECT_EQ(server.api().sessions().size(), 0u);
}

// ---- the session registry alone ----

TEST(SessionRegistry, IdleSessionsExpireAndTheCapHolds) {
  lcnp::web::SessionRegistry reg(2, 0.05);
  const std::string a = reg.add(std::make_unique<lcnp::Session>());
  const std::string b = reg.add(std::make_unique<lcnp::Session>());
  ASSERT_FALSE(a.empty());
  ASSERT_FALSE(b.empty());
  EXPECT_TRUE(reg.add(std::make_unique<lcnp::Session>()).empty());  // the cap
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  ASSERT_NE(reg.get(a), nullptr);  // touching a keeps it alive
  std::this_thread::sleep_for(std::chrono::milliseconds(35));
  EXPECT_EQ(reg.expire(), 1u);     // b was idle 65 ms > 50 ms, a only 35 ms
  EXPECT_EQ(reg.get(b), nullptr);
  EXPECT_NE(reg.get(a), nullptr);
  EXPECT_FALSE(reg.add(std::make_unique<lcnp::Session>()).empty());
}

// Issue #17: a raw client cannot step or run a task whose goal is inside an obstacle: 409 with the
// reason naming the pose and the obstacle, until accept_snap.
TEST_F(Api, AGoalInsideAnObstacleIsRefusedWithTheReasonUntilAccepted) {
  const std::string id = createNamed();
  const std::string base = "/api/sessions/" + id;
  json mid;
  const json doc = librarySceneJson("peg-in-hole");
  for (const json& o : doc["obstacles"])
    if (o["id"] == "block-middle") mid = o;
  ASSERT_FALSE(mid.is_null());
  double cx = 0, cy = 0;  // the block is a rectangle: its vertex mean is inside
  const json& outer = mid["polygon"]["outer"];
  for (const json& p : outer) cx += p[0].get<double>() / double(outer.size()), cy += p[1].get<double>() / double(outer.size());
  ASSERT_EQ(post(base + "/command", json{{"cmd", "set_goal"}, {"x", cx}, {"y", cy}, {"theta_deg", 0}}.dump()).status, 200);

  HttpResult check = post(base + "/command", R"({"cmd": "pose_check"})");
  ASSERT_EQ(check.status, 200) << check.body;
  EXPECT_TRUE(body(check)["blocked"]);
  EXPECT_EQ(body(check)["poses"][1]["obstacles"][0], "block-middle");

  for (const char* route : {"/step", "/plan", "/run"}) {
    HttpResult r = post(base + route, "{}");
    EXPECT_EQ(r.status, 409) << route << " " << r.body;
    const std::string reason = body(r).value("reason", "");
    EXPECT_NE(reason.find("the goal pose"), std::string::npos) << route << " " << r.body;
    EXPECT_NE(reason.find("block-middle"), std::string::npos) << route << " " << r.body;
  }
  EXPECT_TRUE(body(get(base + "/state"))["run"].is_null());

  HttpResult a = post(base + "/command", R"({"cmd": "accept_snap"})");
  ASSERT_EQ(a.status, 200) << a.body;
  HttpResult st = post(base + "/step", "{}");
  EXPECT_EQ(st.status, 200) << st.body;
  EXPECT_FALSE(body(get(base + "/state"))["run"].is_null());
}
