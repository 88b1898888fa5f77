// Through the web API, as the browser met it: choosing backend rig with the address "nonsense" is
// refused at once (400, HOST:PORT), and a step that fails (a World that cannot be made, an
// unreachable rig) leaves the session where cancel, reset and a backend switch answer 200 (they
// answered 409 for good: the session stayed "building").
#include "tests/web/http_client.h"
#include "web/server.h"

#include "core/session/session.h"
#include "core/util/error.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <thread>

using nlohmann::json;
using webtest::HttpClient;
using webtest::HttpResult;

namespace {

class FailedCommands : public ::testing::Test {
 protected:
  void SetUp() override {
    lcnp::Session::registerBackend("broken-web-rig", [](const lcnp::WorldContext&) -> std::shared_ptr<lcnp::World> {
      throw lcnp::InputError("", "/options/address", "the rig cannot be made");
    });
    lcnp::web::ServerOptions o;
    o.port = 0;
    server_ = std::make_unique<lcnp::web::Server>(o);
    server_->start();
    http_ = std::make_unique<HttpClient>(server_->port());
    const json params = {{"grid_nx", 64}, {"grid_ny", 64}, {"grid_nt", 36}, {"push_levels", 1}, {"k", 2}, {"l", 3}};
    HttpResult r = post("/api/sessions", json{{"scene_id", "peg-in-hole"}, {"params", params}}.dump());
    ASSERT_EQ(r.status, 201) << r.body;
    base_ = "/api/sessions/" + json::parse(r.body)["id"].get<std::string>();
  }
  void TearDown() override {
    http_.reset();
    server_.reset();
  }
  HttpResult get(const std::string& p) { return http_->request("GET", p); }
  HttpResult post(const std::string& p, const std::string& b) {
    return http_->request("POST", p, b, {{"Content-Type", "application/json"}});
  }
  std::string status() { return json::parse(get(base_ + "/state").body)["status"].get<std::string>(); }
  std::string backend() { return json::parse(get(base_ + "/backend").body)["backend"].get<std::string>(); }
  void expectUsable() {
    const std::string st = status();
    EXPECT_TRUE(st != "building" && st != "planning" && st != "running") << st;
    EXPECT_EQ(post(base_ + "/cancel", "").status, 200);
    EXPECT_EQ(post(base_ + "/reset", "").status, 200);
    HttpResult b = post(base_ + "/backend", R"({"name": "sim"})");
    EXPECT_EQ(b.status, 200) << b.body;
    EXPECT_EQ(backend(), "sim");
    HttpResult s = post(base_ + "/step", "");
    EXPECT_EQ(s.status, 200) << s.body;
  }

  std::unique_ptr<lcnp::web::Server> server_;
  std::unique_ptr<HttpClient> http_;
  std::string base_;
};

} // namespace

TEST_F(FailedCommands, ABadRigAddressIsRefusedWhenChosen) {
  HttpResult r = post(base_ + "/backend", R"({"name": "rig", "options": {"address": "nonsense"}})");
  EXPECT_EQ(r.status, 400) << r.body;
  EXPECT_NE(r.body.find("HOST:PORT"), std::string::npos) << r.body;
  EXPECT_EQ(backend(), "sim");
  HttpResult s = post(base_ + "/step", "");  // the step the browser pressed next
  EXPECT_EQ(s.status, 200) << s.body;
  expectUsable();
}

TEST_F(FailedCommands, AStepWhoseWorldCannotBeMadeLeavesTheSessionUsable) {
  ASSERT_EQ(post(base_ + "/backend", R"({"name": "broken-web-rig", "options": {"address": "x:1"}})").status, 200);
  HttpResult s = post(base_ + "/step", "");
  EXPECT_EQ(s.status, 400) << s.body;
  EXPECT_NE(s.body.find("cannot be made"), std::string::npos) << s.body;
  EXPECT_EQ(status(), "error");
  expectUsable();
}

TEST_F(FailedCommands, AnUnreachableRigFailsTheStepAndTheSessionStaysUsable) {
  HttpResult b = post(base_ + "/backend", R"({"name": "rig", "options": {"address": "127.0.0.1:1", "connect_timeout_ms": 200}})");
  ASSERT_EQ(b.status, 200) << b.body;
  HttpResult s = post(base_ + "/step", "");
  ASSERT_EQ(s.status, 200) << s.body;
  const json rec = json::parse(s.body)["records"][0];
  EXPECT_EQ(rec["outcome"], "fail") << rec.dump();
  EXPECT_NE(rec["note"].get<std::string>().find("cannot connect to 127.0.0.1:1"), std::string::npos) << rec.dump();
  EXPECT_EQ(status(), "failed");
  expectUsable();
}
