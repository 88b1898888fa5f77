// The routes for the hardware side and the 3-D view: the facet mesh, the run log while a run goes,
// choosing the backend (with options), its status and the e-stop, the camera panel (JSON + PNG), the
// context of any cell (replay), and the backend status in the WebSocket state. A fake "rig" backend
// (a slowed simulation reporting rig-style status and a camera frame) stands in for the hardware.
#include "tests/web/http_client.h"
#include "web/server.h"

#include "core/control/simulator.h"
#include "core/session/session.h"
#include "core/util/error.h"

#include <civetweb.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <mutex>
#include <sstream>
#include <thread>

using nlohmann::json;
using webtest::HttpClient;
using webtest::HttpResult;

namespace {

const json kQuick = {{"grid_nx", 64}, {"grid_ny", 64}, {"grid_nt", 36}, {"push_levels", 1}, {"k", 2}, {"l", 3}};

// A simulation that reports what a rig reports, holds a camera frame, and honours the e-stop.
class FakeRig : public lcnp::World {
 public:
  FakeRig(std::shared_ptr<lcnp::World> sim, std::string address) : sim_(std::move(sim)), address_(std::move(address)) {
    auto f = std::make_shared<lcnp::GrayImage>();
    f->width = 64;
    f->height = 48;
    f->pixels.assign(size_t(f->width * f->height), 230);
    for (int y = 10; y < 30; ++y)
      for (int x = 20; x < 44; ++x) f->pixels[size_t(y * f->width + x)] = 20;  // a dark object on bright
    f->stamp_s = 12.5;
    frame_ = f;
  }
  std::string kind() const override { return "rig"; }
  lcnp::Pose2 sense() override { return sim_->sense(); }
  lcnp::PushResult act(const lcnp::PushAction& p) override {
    if (estop_) throw lcnp::WorldFault("e-stop pressed");
    std::this_thread::sleep_for(std::chrono::milliseconds(15));  // slow enough to watch a run go
    ++pushes_;
    return sim_->act(p);
  }
  std::optional<lcnp::Pose2> truePose() const override { return sim_->truePose(); }
  nlohmann::json status() const override {
    json frames = json::array();
    for (int i = 0; i < 7; ++i) frames.push_back({0.1 * i, 0.0, 0.5 - 0.05 * i});
    return {{"kind", "rig"}, {"address", address_}, {"link", "up"}, {"heartbeat_age_ms", 12},
            {"estop", bool(estop_)}, {"faults", estop_ ? json::array({"e-stop"}) : json::array()},
            {"last_error", ""},
            {"arm", {{"joints", {0, 0.1, 0.2, 0, 0, 0}}, {"frames", frames}, {"tool", {0.6, 0, 0.2}},
                     {"waypoints", {{0.5, 0, 0.3}, {0.5, 0, 0.2}, {0.6, 0, 0.2}, {0.6, 0, 0.3}}},
                     {"trajectory_progress", 0.5}, {"queue", 0}, {"moving", !estop_}}},
            {"camera", {{"frames", 1}, {"last_stamp_s", 12.5}, {"age_ms", 5}, {"stale", false}}},
            {"pushes", int(pushes_)}};
  }
  void emergencyStop() override { estop_ = true; }
  std::shared_ptr<const lcnp::GrayImage> lastFrame() const override { return frame_; }

 private:
  std::shared_ptr<lcnp::World> sim_;
  std::string address_;
  std::shared_ptr<const lcnp::GrayImage> frame_;
  std::atomic<bool> estop_{false};
  std::atomic<int> pushes_{0};
};

void registerFakeRig() {
  lcnp::Session::registerBackend("fake-rig", [](const lcnp::WorldContext& c) -> std::shared_ptr<lcnp::World> {
    if (!c.options.contains("address") || !c.options["address"].is_string())
      throw lcnp::InputError("", "/options/address", "the fake rig needs an address");
    lcnp::SimWorldConfig w;
    w.control_noise = w.sensing_noise = false;
    auto sim = std::make_shared<lcnp::SimWorld>(lcnp::makePushSimulator(c.env, c.push, c.seed), c.start, w);
    return std::make_shared<FakeRig>(sim, c.options["address"].get<std::string>());
  });
}

class Hardware : public ::testing::Test {
 protected:
  void SetUp() override {
    registerFakeRig();
    lcnp::web::ServerOptions o;
    o.port = 0;
    server_ = std::make_unique<lcnp::web::Server>(o);
    server_->start();
    http_ = std::make_unique<HttpClient>(server_->port());
    HttpResult r = post("/api/sessions", json{{"scene_id", "peg-in-hole"}, {"params", kQuick}}.dump());
    ASSERT_EQ(r.status, 201) << r.body;
    base_ = "/api/sessions/" + json::parse(r.body)["id"].get<std::string>();
  }
  void TearDown() override {
    http_.reset();
    server_.reset();
  }
  HttpResult get(const std::string& p) { return http_->request("GET", p); }
  HttpResult post(const std::string& p, const std::string& b) { return http_->request("POST", p, b); }
  static json body(const HttpResult& r) { return json::parse(r.body); }
  std::string waitStatus(std::initializer_list<const char*> wanted, double timeout_s = 20) {
    const auto t0 = std::chrono::steady_clock::now();
    std::string st;
    while (std::chrono::steady_clock::now() - t0 < std::chrono::duration<double>(timeout_s)) {
      st = body(get(base_ + "/state"))["status"];
      for (const char* w : wanted)
        if (st == w) return st;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return st;
  }

  std::unique_ptr<lcnp::web::Server> server_;
  std::unique_ptr<HttpClient> http_;
  std::string base_;
};

size_t lines(const std::string& s) {
  std::istringstream in(s);
  std::string l;
  size_t n = 0;
  while (std::getline(in, l))
    if (!l.empty()) {
      EXPECT_FALSE(json::parse(l, nullptr, false).is_discarded()) << l;
      ++n;
    }
  return n;
}

} // namespace

TEST_F(Hardware, FacetMeshIsJsonWithValidTriangles) {
  HttpResult r = get(base_ + "/facets");
  ASSERT_EQ(r.status, 200) << r.body;
  json m = body(r);
  ASSERT_GT(m["vertices"].size(), 3u);
  ASSERT_GT(m["triangles"].size(), 0u);
  EXPECT_EQ(m["vertex_count"], m["vertices"].size());
  EXPECT_EQ(m["triangle_count"], m["triangles"].size());
  const json ws = m["workspace"];
  const size_t nv = m["vertices"].size();
  for (const json& v : m["vertices"]) {
    ASSERT_EQ(v.size(), 3u);
    EXPECT_GE(v[2].get<double>(), -1e-6);  // θ in degrees: [0, 360] plus a wrapped interval's excess
    EXPECT_LE(v[2].get<double>(), 720.0);
  }
  for (const json& t : m["triangles"])
    for (const json& i : t) {
      EXPECT_GE(i.get<int>(), 0);
      EXPECT_LT(i.get<size_t>(), nv);
    }
  // some vertex θ beyond one radian: the mesh is in degrees, not radians
  double max_theta = 0;
  for (const json& v : m["vertices"]) max_theta = std::max(max_theta, v[2].get<double>());
  EXPECT_GT(max_theta, 6.3);
  // it is computed with the C-space, which now exists
  EXPECT_TRUE(body(get(base_ + "/state"))["cspace"].is_object());
  EXPECT_EQ(http_->request("POST", base_ + "/facets").status, 405);
}

TEST_F(Hardware, RunLogDownloadsWhileARunGoes) {
  ASSERT_EQ(post(base_ + "/backend", R"({"name": "fake-rig", "options": {"address": "127.0.0.1:7650"}})").status, 200);
  ASSERT_EQ(post(base_ + "/plan", "").status, 200);
  ASSERT_EQ(post(base_ + "/run", "").status, 202);
  ASSERT_EQ(waitStatus({"running"}, 5), "running");
  // wait for a few cycles, then read the log mid-run: 200 (not 409), the records so far
  size_t mid = 0;
  for (int i = 0; i < 200 && mid < 2; ++i) {
    HttpResult l = get(base_ + "/log");
    ASSERT_EQ(l.status, 200) << l.body;
    EXPECT_EQ(l.headers["content-type"], "application/x-ndjson");
    mid = lines(l.body);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_EQ(body(get(base_ + "/state"))["status"], "running");
  EXPECT_GE(mid, 2u);
  ASSERT_EQ(post(base_ + "/pause", "").status, 200);
  ASSERT_EQ(waitStatus({"paused", "succeeded", "failed"}), "paused");
  const size_t after = lines(get(base_ + "/log").body);
  EXPECT_GE(after, mid);
}

TEST_F(Hardware, ChooseBackendWithOptionsAndErrors) {
  HttpResult g = get(base_ + "/backend");
  ASSERT_EQ(g.status, 200) << g.body;
  EXPECT_EQ(body(g)["backend"], "sim");
  EXPECT_EQ(body(g)["status"]["backend"], "sim");
  EXPECT_EQ(body(g)["status"]["live"], false);
  const json names = body(g)["backends"];
  EXPECT_NE(std::find(names.begin(), names.end(), "fake-rig"), names.end());

  EXPECT_EQ(post(base_ + "/backend", R"({"name": "nope"})").status, 400);
  EXPECT_EQ(post(base_ + "/backend", R"({"name": 3})").status, 400);
  EXPECT_EQ(post(base_ + "/backend", R"({"name": "sim", "options": []})").status, 400);
  EXPECT_EQ(post(base_ + "/backend", R"({"name": "sim", "options": {"address": 7}})").status, 400);
  EXPECT_EQ(post(base_ + "/backend", R"({"name": )").status, 400);
  EXPECT_EQ(http_->request("DELETE", base_ + "/backend").status, 405);
  EXPECT_EQ(body(get(base_ + "/state"))["backend"], "sim");  // unchanged by the refusals

  HttpResult p = post(base_ + "/backend", R"({"name": "fake-rig", "options": {"address": "10.0.0.7:7650"}})");
  ASSERT_EQ(p.status, 200) << p.body;
  EXPECT_EQ(body(p)["backend"], "fake-rig");
  EXPECT_EQ(body(get(base_ + "/state"))["backend"], "fake-rig");
  // the options reach the World: a step makes it, and its status carries the address
  ASSERT_EQ(post(base_ + "/step", "").status, 200);
  json st = body(get(base_ + "/backend"))["status"];
  EXPECT_EQ(st["kind"], "rig");
  EXPECT_EQ(st["address"], "10.0.0.7:7650");
  EXPECT_EQ(st["live"], true);
  EXPECT_EQ(st["arm"]["frames"].size(), 7u);
  // the state (REST) carries it too
  EXPECT_EQ(body(get(base_ + "/state"))["backend_status"]["address"], "10.0.0.7:7650");
  // bad options fail at the run, as the backend reports them
  ASSERT_EQ(post(base_ + "/backend", R"({"name": "fake-rig"})").status, 200);
  HttpResult bad = post(base_ + "/step", "");
  EXPECT_EQ(bad.status, 400) << bad.body;
  EXPECT_NE(body(bad)["error"].get<std::string>().find("address"), std::string::npos);
}

TEST_F(Hardware, EmergencyStopStopsARunningRig) {
  // without a run: answered, nothing live
  HttpResult e0 = post(base_ + "/estop", "");
  ASSERT_EQ(e0.status, 200) << e0.body;
  EXPECT_EQ(body(e0)["live"], false);

  ASSERT_EQ(post(base_ + "/backend", R"({"name": "fake-rig", "options": {"address": "127.0.0.1:7650"}})").status, 200);
  ASSERT_EQ(post(base_ + "/plan", "").status, 200);
  ASSERT_EQ(post(base_ + "/run", "").status, 202);
  ASSERT_EQ(waitStatus({"running"}, 5), "running");
  std::this_thread::sleep_for(std::chrono::milliseconds(60));
  // through the command route too (not refused as busy)
  HttpResult e = post(base_ + "/command", R"({"cmd": "estop"})");
  ASSERT_EQ(e.status, 200) << e.body;
  const std::string end = waitStatus({"paused", "failed", "succeeded"}, 5);
  EXPECT_TRUE(end == "paused" || end == "failed") << end;
  json st = body(get(base_ + "/backend"))["status"];
  EXPECT_EQ(st["estop"], true);
  EXPECT_EQ(st["arm"]["moving"], false);
  const int pushes = st["pushes"];
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(body(get(base_ + "/backend"))["status"]["pushes"], pushes);  // no motion after the stop
  EXPECT_EQ(post(base_ + "/command", R"({"cmd": "backend_status"})").status, 200);
}

TEST_F(Hardware, CameraJsonAndPngSyntheticThenBackendFrame) {
  HttpResult j = get(base_ + "/camera");
  ASSERT_EQ(j.status, 200) << j.body;
  json v = body(j);
  EXPECT_EQ(v["source"], "synthetic");
  ASSERT_GT(v["width"].get<int>(), 0);
  ASSERT_GT(v["height"].get<int>(), 0);
  ASSERT_TRUE(v["calibration"].contains("image_to_table"));
  EXPECT_EQ(v["calibration"]["image_to_table"].size(), 3u);
  EXPECT_GE(v["calibration"]["points"].size(), 4u);
  ASSERT_GE(v["detections"].size(), 1u) << v.dump();  // the peg, rendered where the task starts it
  const json& d = v["detections"][0];
  for (const char* k : {"model", "x_px", "y_px", "theta_deg", "score", "ambiguous", "outline_px", "x_m", "y_m"})
    EXPECT_TRUE(d.contains(k)) << k;
  // the found object is near the task's start
  json s = body(get(base_ + "/state"));
  EXPECT_NEAR(d["x_m"].get<double>(), s["task"]["start"]["x"].get<double>(), 0.02);
  EXPECT_NEAR(d["y_m"].get<double>(), s["task"]["start"]["y"].get<double>(), 0.02);
  EXPECT_TRUE(body(get(base_ + "/camera?detect=0"))["detections"].empty());
  EXPECT_EQ(get(base_ + "/camera?detect=maybe").status, 400);

  HttpResult png = get(base_ + "/camera.png");
  ASSERT_EQ(png.status, 200);
  EXPECT_EQ(png.headers["content-type"], "image/png");
  ASSERT_GT(png.body.size(), 24u);
  EXPECT_EQ(png.body.substr(1, 3), "PNG");
  auto be32 = [&](size_t at) {
    return (uint32_t(uint8_t(png.body[at])) << 24) | (uint32_t(uint8_t(png.body[at + 1])) << 16) |
           (uint32_t(uint8_t(png.body[at + 2])) << 8) | uint32_t(uint8_t(png.body[at + 3]));
  };
  EXPECT_EQ(be32(16), v["width"].get<uint32_t>());  // IHDR width, height
  EXPECT_EQ(be32(20), v["height"].get<uint32_t>());

  // with a live rig, its own frame
  ASSERT_EQ(post(base_ + "/backend", R"({"name": "fake-rig", "options": {"address": "127.0.0.1:1"}})").status, 200);
  ASSERT_EQ(post(base_ + "/step", "").status, 200);
  json rv = body(get(base_ + "/camera?detect=0"));
  EXPECT_EQ(rv["source"], "fake-rig");
  EXPECT_EQ(rv["width"], 64);
  EXPECT_EQ(rv["height"], 48);
  EXPECT_DOUBLE_EQ(rv["stamp_s"].get<double>(), 12.5);
  HttpResult rpng = get(base_ + "/camera.png");
  ASSERT_EQ(rpng.status, 200);
  EXPECT_EQ(rpng.body.substr(1, 3), "PNG");
}

TEST_F(Hardware, ContextOfAnyCellForReplay) {
  EXPECT_EQ(get(base_ + "/context?cell=1,2,3").status, 409);  // no C-space yet
  ASSERT_EQ(post(base_ + "/build_cspace", "").status, 200);
  HttpResult r = get(base_ + "/context?cell=10,20,3");
  ASSERT_EQ(r.status, 200) << r.body;
  json c = body(r);
  EXPECT_EQ(c["current"]["cell"], json({10, 20, 3}));
  EXPECT_EQ(c["neighbours"].size(), 6u);
  EXPECT_EQ(c["neighbours"][0]["cell"], json({11, 20, 3}));  // +x first (DESIGN.md order)
  for (const char* bad : {"1,2", "a,b,c", "1,2,3,4", "-1,0,0", "64,0,0", "0,0,36", "", "1,,2", "99999999999,1,1"})
    EXPECT_EQ(get(base_ + "/context?cell=" + std::string(bad)).status, 400) << bad;
  // without ?cell the run's cell (409 before a run)
  EXPECT_EQ(get(base_ + "/context").status, 409);
}

namespace {
struct WsInbox {
  std::mutex mu;
  std::vector<json> msgs;
};
int wsData(mg_connection*, int bits, char* data, size_t len, void* user) {
  if ((bits & 0xf) != MG_WEBSOCKET_OPCODE_TEXT) return 1;
  auto* in = static_cast<WsInbox*>(user);
  std::lock_guard<std::mutex> l(in->mu);
  in->msgs.push_back(json::parse(std::string(data, len), nullptr, false));
  return 1;
}
} // namespace

TEST_F(Hardware, WebSocketStateCarriesTheBackendStatus) {
  WsInbox in;
  char err[256] = "";
  mg_connection* c = mg_connect_websocket_client("127.0.0.1", server_->port(), 0, err, sizeof err,
                                                 (base_ + "/ws").c_str(), nullptr, wsData, nullptr, &in);
  ASSERT_NE(c, nullptr) << err;
  bool sim_seen = false, rig_seen = false;
  for (int i = 0; i < 300 && !sim_seen; ++i) {  // the state on connect, before the backend changes
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    std::lock_guard<std::mutex> l(in.mu);
    for (const json& m : in.msgs)
      if (m.value("type", "") == "state" && m["state"]["backend_status"].value("backend", "") == "sim" &&
          m["state"]["backend_status"].value("live", true) == false)
        sim_seen = true;
  }
  ASSERT_EQ(post(base_ + "/backend", R"({"name": "fake-rig", "options": {"address": "127.0.0.1:9"}})").status, 200);
  ASSERT_EQ(post(base_ + "/step", "").status, 200);
  for (int i = 0; i < 300 && !rig_seen; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    std::lock_guard<std::mutex> l(in.mu);
    for (const json& m : in.msgs) {
      if (m.value("type", "") != "state") continue;
      const json& bs = m["state"]["backend_status"];
      if (bs.value("kind", "") == "rig" && bs.value("address", "") == "127.0.0.1:9" && bs["arm"]["frames"].size() == 7)
        rig_seen = true;
    }
  }
  mg_close_connection(c);
  EXPECT_TRUE(sim_seen);
  EXPECT_TRUE(rig_seen);
}
