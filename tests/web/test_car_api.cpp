// The car domain over the web API (docs/web-api.md "Car scenes", docs/car.md) on 127.0.0.1: the
// scene list, a car session by name and inline, POST /car_run with the result in /state and on the
// WebSocket, the pushing-only routes refused with 409 in the car domain (and car_run in a pushing
// one), bad car scenes answered 400 with the JSON pointer, and no file outside the library loaded.
#include "tests/web/http_client.h"
#include "web/server.h"

#include "core/car/car_scene.h"
#include "core/util/files.h"

#include <civetweb.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>

using nlohmann::json;
using webtest::HttpClient;
using webtest::HttpResult;
using Clock = std::chrono::steady_clock;

namespace {

json carSceneFile(const std::string& name) {
  return json::parse(lcnp::readFile(lcnp::carLibraryPath(name)));
}

class CarApi : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    lcnp::web::ServerOptions o;
    o.port = 0;
    o.max_sessions = 8;
    server_ = new lcnp::web::Server(o);
    server_->start();
  }
  static void TearDownTestSuite() {
    delete server_;
    server_ = nullptr;
  }
  void TearDown() override {
    for (auto& e : server_->api().sessions().list()) server_->api().sessions().remove(e->id);
  }

  HttpResult get(const std::string& path) { return http_.request("GET", path); }
  HttpResult post(const std::string& path, const json& body) { return http_.request("POST", path, body.dump()); }
  static json body(const HttpResult& r) { return json::parse(r.body); }

  std::string create(const json& req) {
    HttpResult r = post("/api/sessions", req);
    EXPECT_EQ(r.status, 201) << r.body;
    return r.status == 201 ? body(r)["id"].get<std::string>() : "";
  }

  // Polls /state until the car run has ended (bounded in count and in time); the last state.
  json waitCarRun(const std::string& id) {
    json st;
    const auto deadline = Clock::now() + std::chrono::seconds(60);
    for (int i = 0; i < 1200 && Clock::now() < deadline; ++i) {
      HttpResult r = get("/api/sessions/" + id + "/state");
      EXPECT_EQ(r.status, 200) << r.body;
      if (r.status != 200) break;
      st = body(r);
      const std::string s = st["status"];
      if ((s == "succeeded" || s == "failed") && !st["car_run"].is_null()) return st;
      if (s == "error") break;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    ADD_FAILURE() << "the car run did not finish: " << st.dump().substr(0, 400);
    return st;
  }

  static lcnp::web::Server* server_;
  HttpClient http_{server_->port()};
};
lcnp::web::Server* CarApi::server_ = nullptr;

} // namespace

TEST_F(CarApi, ScenesListsTheCarScenesBesideThePushingOnes) {
  HttpResult r = get("/api/scenes");
  ASSERT_EQ(r.status, 200);
  const json j = body(r);
  ASSERT_TRUE(j["scenes"].is_array());
  ASSERT_TRUE(j["car_scenes"].is_array());
  const auto& push = j["scenes"];
  const auto& car = j["car_scenes"];
  EXPECT_NE(std::find(push.begin(), push.end(), "peg-in-hole"), push.end());
  EXPECT_NE(std::find(car.begin(), car.end(), "parallel-park"), car.end());
  EXPECT_EQ(std::find(push.begin(), push.end(), "parallel-park"), push.end()) << "car scenes stay out of the old key";
  for (const auto& n : car) EXPECT_EQ(std::find(push.begin(), push.end(), n), push.end()) << n;
}

TEST_F(CarApi, CreateByNameRunAndReadTheResultInState) {
  HttpResult c = post("/api/sessions", {{"scene_id", "parallel-park"}});
  ASSERT_EQ(c.status, 201) << c.body;
  EXPECT_EQ(body(c)["domain"], "car");
  EXPECT_EQ(body(c)["scene"], "parallel-park");
  const std::string id = body(c)["id"];

  json st = body(get("/api/sessions/" + id + "/state?scene=1"));
  EXPECT_EQ(st["domain"], "car");
  EXPECT_TRUE(st["scene"].is_null());
  EXPECT_EQ(st["car_scene"]["name"], "parallel-park");
  EXPECT_TRUE(st["car_run"].is_null());
  for (const char* p : {"car_rmax", "car_kmax", "car_noise", "car_track_steps", "seed"})
    EXPECT_TRUE(st["params"].contains(p)) << p;
  const int rmax = st["params"]["car_rmax"];
  const json summary = body(get("/api/sessions/" + id));
  EXPECT_EQ(summary["domain"], "car");
  EXPECT_EQ(summary["scene"], "parallel-park");

  HttpResult run = post("/api/sessions/" + id + "/car_run", json::object());
  ASSERT_EQ(run.status, 202) << run.body;
  st = waitCarRun(id);
  const json& cr = st["car_run"];
  ASSERT_TRUE(cr.is_object()) << st.dump().substr(0, 300);
  EXPECT_TRUE(cr["found"].get<bool>()) << cr.value("reason", json()).dump();
  EXPECT_GT(cr["path_length"].get<double>(), 0);
  EXPECT_GE(cr["reversals"].get<int>(), 0);
  EXPECT_LE(cr["reversals"].get<int>(), rmax);
  EXPECT_EQ(st["status"], cr["success"].get<bool>() ? "succeeded" : "failed");
  // the poses for drawing: the path from (near) the start to the goal, inside the workspace
  ASSERT_GT(cr["path"].size(), 2u);
  ASSERT_GT(cr["tracked"].size(), 1u);
  const json scene = carSceneFile("parallel-park");
  const auto& ws = scene["workspace"];
  for (const auto& p : cr["path"]) {
    EXPECT_GE(p[0].get<double>(), ws[0].get<double>());
    EXPECT_LE(p[0].get<double>(), ws[2].get<double>());
    EXPECT_GE(p[1].get<double>(), ws[1].get<double>());
    EXPECT_LE(p[1].get<double>(), ws[3].get<double>());
  }
  const auto& last = cr["path"].back();
  EXPECT_NEAR(last[0].get<double>(), scene["goal"]["x"].get<double>(), 0.5);
  EXPECT_NEAR(last[1].get<double>(), scene["goal"]["y"].get<double>(), 0.5);
  EXPECT_TRUE(cr["holonomic"]["waypoints"].is_array());
  EXPECT_TRUE(cr["holonomic"]["plain_tracked"].is_array());
}

TEST_F(CarApi, CarRunTakesParametersAndKeepsWithinRmax) {
  const std::string id = create({{"scene_id", "dead-end-turn"}, {"params", {{"car_noise", false}}}});
  ASSERT_FALSE(id.empty());
  ASSERT_EQ(post("/api/sessions/" + id + "/car_run", {{"params", {{"car_rmax", 1}}}}).status, 202);
  const json st = waitCarRun(id);
  EXPECT_EQ(st["params"]["car_rmax"], 1);
  EXPECT_EQ(st["params"]["car_noise"], false);
  if (st["car_run"]["found"].get<bool>()) EXPECT_LE(st["car_run"]["reversals"].get<int>(), 1);
  else EXPECT_FALSE(st["car_run"]["reason"].get<std::string>().empty());
  // a bad parameter is refused before anything runs; a stray key too
  HttpResult bad = post("/api/sessions/" + id + "/car_run", {{"params", {{"car_rmax", -4}}}});
  EXPECT_EQ(bad.status, 400) << bad.body;
  EXPECT_EQ(post("/api/sessions/" + id + "/car_run", {{"rmax", 1}}).status, 400);
  EXPECT_EQ(post("/api/sessions/" + id + "/car_run", {{"params", 3}}).status, 400);
  EXPECT_EQ(http_.request("GET", "/api/sessions/" + id + "/car_run").status, 405);
}

TEST_F(CarApi, PushingRoutesAreConflictsInTheCarDomain) {
  const std::string id = create({{"scene_id", "garage"}});
  ASSERT_FALSE(id.empty());
  const std::string s = "/api/sessions/" + id;
  for (const char* route : {"plan", "build_cspace", "step", "run", "reset"}) {
    HttpResult r = post(s + "/" + route, json::object());
    EXPECT_EQ(r.status, 409) << route << ": " << r.body;
    EXPECT_NE(body(r)["error"].get<std::string>().find("car scene"), std::string::npos) << r.body;
  }
  for (const std::string route : {"slice", "slice?format=json", "context", "context?cell=1,1,1",
                                  "next_segment?x=1&y=1", "facets", "camera", "camera.png", "log"}) {
    HttpResult r = get(s + "/" + route);
    EXPECT_EQ(r.status, 409) << route << ": " << r.body;
    EXPECT_NE(body(r).value("error", "").find("car scene"), std::string::npos) << route << ": " << r.body;
  }
  for (const json& cmd : {json{{"cmd", "plan"}}, json{{"cmd", "run"}, {"async", true}}, json{{"cmd", "step"}}})
    EXPECT_EQ(post(s + "/command", cmd).status, 409) << cmd.dump();
  // the commands that make no sense without a pushing scene are input errors, never a 500
  for (const json& cmd : {json{{"cmd", "set_start"}, {"x", 1}, {"y", 1}, {"theta_deg", 0}}, json{{"cmd", "select_task"}}}) {
    HttpResult r = post(s + "/command", cmd);
    EXPECT_GE(r.status, 400) << cmd.dump();
    EXPECT_LT(r.status, 500) << cmd.dump() << ": " << r.body;
  }
  // the session is still fine, and GET /scene gives the car scene's drawing
  EXPECT_EQ(body(get(s + "/state"))["status"], "idle");
  HttpResult sc = get(s + "/scene");
  ASSERT_EQ(sc.status, 200) << sc.body;
  const json d = body(sc);
  EXPECT_EQ(d["domain"], "car");
  EXPECT_EQ(d["car_scene"]["name"], "garage");
  EXPECT_EQ(d["drawing"]["car"]["outer"].size(), 4u);
  EXPECT_EQ(d["drawing"]["obstacles"].size(), carSceneFile("garage")["obstacles"].size());
  EXPECT_EQ(d["drawing"]["workspace"], carSceneFile("garage")["workspace"]);

  // and the other way round: car_run in a pushing session
  const std::string pid = create({{"scene_id", "peg-in-hole"}});
  HttpResult r = post("/api/sessions/" + pid + "/car_run", json::object());
  EXPECT_EQ(r.status, 409) << r.body;
  EXPECT_EQ(post("/api/sessions/" + pid + "/command", {{"cmd", "car_run"}}).status, 409);
}

TEST_F(CarApi, InlineCarScenesAndBadOnesWithTheirJsonPointer) {
  json good = carSceneFile("open-lot");
  good["name"] = "my-lot";
  HttpResult ok = post("/api/sessions", {{"scene", good}});
  ASSERT_EQ(ok.status, 201) << ok.body;
  EXPECT_EQ(body(ok)["domain"], "car");
  EXPECT_EQ(body(ok)["scene"], "my-lot");

  struct Case {
    std::function<void(json&)> spoil;
    std::string pointer;
  };
  const std::vector<Case> cases = {
      {[](json& j) { j["car"]["wheelbase"] = "long"; }, "/car/wheelbase"},
      {[](json& j) { j["colour"] = "red"; }, "/colour"},
      {[](json& j) { j["obstacles"][0]["polygon"]["outer"] = json::parse("[[0,0],[1,1],[1,0],[0,1]]"); },
       "/obstacles/0/polygon/outer"},
      {[](json& j) { j["start"] = {{"x", 4.0}, {"y", 1.0}, {"theta_deg", 0}}; }, "/start"},
  };
  for (const Case& c : cases) {
    json bad = carSceneFile("parallel-park");
    c.spoil(bad);
    HttpResult r = post("/api/sessions", {{"scene", bad}});
    ASSERT_EQ(r.status, 400) << c.pointer << ": " << r.body;
    const json e = body(r);
    EXPECT_EQ(e["json_path"], c.pointer) << r.body;
    EXPECT_FALSE(e["reason"].get<std::string>().empty());
    EXPECT_NE(e["error"].get<std::string>().find(c.pointer), std::string::npos) << r.body;
    // the same through load in an existing session; the session keeps its scene
    const std::string id = body(ok)["id"];
    HttpResult l = post("/api/sessions/" + id + "/command", {{"cmd", "load"}, {"scene", bad}});
    EXPECT_EQ(l.status, 400) << l.body;
    EXPECT_EQ(body(l)["json_path"], c.pointer);
  }
  EXPECT_EQ(post("/api/sessions", {{"scene_id", "no-such-lot"}}).status, 404);
  EXPECT_EQ(post("/api/sessions", {{"scene_id", "parallel-park"}, {"task", "t1"}}).status, 400);
  EXPECT_EQ(server_->api().sessions().size(), 1u) << "failed creations leave no session";
}

TEST_F(CarApi, LoadSwitchesDomainsAndReadsOnlyLibraryScenes) {
  const std::string id = create({{"scene_id", "peg-in-hole"},
                                 {"params", {{"grid_nx", 64}, {"grid_ny", 64}, {"grid_nt", 36}}}});
  const std::string s = "/api/sessions/" + id;
  HttpResult l = post(s + "/command", {{"cmd", "load"}, {"path", "corner"}});
  ASSERT_EQ(l.status, 200) << l.body;
  EXPECT_EQ(body(l)["domain"], "car");
  json st = body(get(s + "/state"));
  EXPECT_EQ(st["domain"], "car");
  EXPECT_TRUE(st["path"].is_null());
  // the synchronous car_run command answers with the figures (and the poses when asked)
  HttpResult run = post(s + "/command", {{"cmd", "car_run"}, {"paths", true}});
  ASSERT_EQ(run.status, 200) << run.body.substr(0, 300);
  EXPECT_TRUE(body(run)["found"].get<bool>());
  EXPECT_TRUE(body(run)["path"].is_array());
  EXPECT_FALSE(body(get(s + "/state"))["car_run"].is_null());
  // back to pushing: the car fields go, pushing works again
  ASSERT_EQ(post(s + "/command", {{"cmd", "load"}, {"path", "peg-in-hole"}}).status, 200);
  st = body(get(s + "/state"));
  EXPECT_EQ(st["domain"], "push");
  EXPECT_TRUE(st["car_run"].is_null());
  EXPECT_EQ(post(s + "/plan", json::object()).status, 200);
  // only library names: no paths, no traversal, for load and load_car alike
  const std::string file = lcnp::carLibraryPath("garage");
  for (const json& cmd : {json{{"cmd", "load"}, {"path", file}}, json{{"cmd", "load_car"}, {"path", file}},
                          json{{"cmd", "load_car"}, {"path", "../car/garage"}}, json{{"cmd", "load_car"}, {"path", "peg-in-hole"}},
                          json{{"cmd", "load_car"}}})
    EXPECT_GE(post(s + "/command", cmd).status, 400) << cmd.dump();
  EXPECT_EQ(post(s + "/command", {{"cmd", "load_car"}, {"path", "garage"}}).status, 200);
  EXPECT_EQ(body(get(s + "/state"))["domain"], "car");
}

// ---- the WebSocket carries the car fields ---------------------------------------------------------

namespace {
struct Inbox {
  std::mutex mu;
  std::condition_variable cv;
  std::vector<json> msgs;
  template <class P> bool waitFor(P pred, double timeout_s) {
    std::unique_lock<std::mutex> l(mu);
    const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
    for (size_t seen = 0;;) {
      for (; seen < msgs.size(); ++seen)
        if (pred(msgs[seen])) return true;
      if (cv.wait_until(l, deadline) == std::cv_status::timeout) return false;
    }
  }
};
int onData(mg_connection*, int bits, char* data, size_t len, void* user) {
  auto* in = static_cast<Inbox*>(user);
  if ((bits & 0xf) != MG_WEBSOCKET_OPCODE_TEXT) return 1;
  std::lock_guard<std::mutex> l(in->mu);
  in->msgs.push_back(json::parse(std::string(data, len), nullptr, false));
  in->cv.notify_all();
  return 1;
}
void onClose(const mg_connection*, void* user) { static_cast<Inbox*>(user)->cv.notify_all(); }
} // namespace

TEST_F(CarApi, WebSocketStatesCarryTheCarRun) {
  const std::string id = create({{"scene_id", "slalom"}});
  Inbox in;
  char err[256] = "";
  const std::string path = "/api/sessions/" + id + "/ws";
  mg_connection* c = mg_connect_websocket_client("127.0.0.1", server_->port(), 0, err, sizeof err, path.c_str(),
                                                 nullptr, onData, onClose, &in);
  ASSERT_NE(c, nullptr) << err;
  auto state = [](const json& m) { return m.is_object() && m.value("type", "") == "state" ? m["state"] : json::object(); };
  EXPECT_TRUE(in.waitFor([&](const json& m) { return state(m).value("domain", "") == "car"; }, 5)) << "no car state on connect";
  const std::string cmd = json{{"cmd", "car_run"}, {"async", true}}.dump();
  mg_websocket_client_write(c, MG_WEBSOCKET_OPCODE_TEXT, cmd.data(), cmd.size());
  EXPECT_TRUE(in.waitFor([&](const json& m) {
    const json s = state(m);
    return s.contains("car_run") && s["car_run"].is_object() && s["car_run"]["path"].is_array() && s["car_run"]["found"].is_boolean();
  }, 60)) << "no state with the car run";
  mg_websocket_client_write(c, MG_WEBSOCKET_OPCODE_CONNECTION_CLOSE, "", 0);  // else the close waits for a timeout
  mg_close_connection(c);
}
