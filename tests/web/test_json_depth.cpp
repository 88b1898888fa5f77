// Deeply nested JSON bodies (issue 20): 300 nested arrays in a scene's `camera` (2.7 KB) crashed
// `lcnp serve` — the document was copied and dumped recursively on a worker's small stack. Bodies
// nesting deeper than 64 levels are now refused while parsing (400 with the JSON path), on every
// route that takes a body, and the server keeps answering.
#include "tests/web/http_client.h"
#include "web/server.h"

#include "core/util/files.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

using nlohmann::json;
using webtest::HttpClient;
using webtest::HttpResult;

namespace {

std::string nested(int levels) { return std::string(size_t(levels), '[') + std::string(size_t(levels), ']'); }

const std::map<std::string, std::string> kJson = {{"Content-Type", "application/json"}};

class JsonDepth : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    lcnp::web::ServerOptions o;
    o.port = 0;
    o.static_dir = std::string(LCNP_TEST_ASSETS);
    o.max_sessions = 4;
    server_ = new lcnp::web::Server(o);
    server_->start();
  }
  static void TearDownTestSuite() {
    delete server_;
    server_ = nullptr;
  }
  HttpResult post(const std::string& path, const std::string& body) { return http_.request("POST", path, body, kJson); }
  void expectRefused(const HttpResult& r, const std::string& path_part) {
    EXPECT_EQ(r.status, 400) << r.body;
    const json j = json::parse(r.body, nullptr, false);
    ASSERT_TRUE(j.is_object()) << r.body;
    const std::string why = j.value("error", "");
    EXPECT_NE(why.find("deeper than 64 levels"), std::string::npos) << why;
    EXPECT_NE(why.find(path_part), std::string::npos) << why;
  }
  void expectUp() {
    HttpResult h = http_.request("GET", "/api/health");
    EXPECT_EQ(h.status, 200) << "the server must stay up";
  }
  static lcnp::web::Server* server_;
  HttpClient http_{server_->port()};
};
lcnp::web::Server* JsonDepth::server_ = nullptr;

} // namespace

TEST_F(JsonDepth, ASceneCameraOf300NestedArraysIsA400AndTheServerStaysUp) {
  json scene = json::parse(lcnp::readFile(std::string(LCNP_TEST_ASSETS) + "/environments/open-table.json"));
  // one task and its object: the library scene's hundreds of tasks would make the body a size refusal
  scene["tasks"] = json::array({scene["tasks"][0]});
  json object;
  for (const json& o : scene["objects"])
    if (o["id"] == scene["tasks"][0]["object"]) object = o;
  scene["objects"] = json::array({object});
  std::string body = json{{"scene", scene}}.dump();
  // Splice the raw nesting in: building it as a json value would recurse here too.
  const std::string key = "\"scene\":{";
  body.insert(body.find(key) + key.size(), "\"camera\":" + nested(300) + ",");
  ASSERT_LT(body.size(), 8000u);
  expectRefused(post("/api/sessions", body), "/scene/camera/0/0");
  expectUp();
  EXPECT_EQ(server_->api().sessions().size(), 0u);
}

TEST_F(JsonDepth, AThousandLevelsThroughCommandAndBackendAre400s) {
  HttpResult c = post("/api/sessions", json{{"scene_id", "open-table"}}.dump());
  ASSERT_EQ(c.status, 201) << c.body;
  const std::string id = json::parse(c.body)["id"];
  const std::string base = "/api/sessions/" + id;
  expectRefused(post(base + "/command", "{\"cmd\": \"set_param\", \"name\": \"k\", \"value\": " + nested(1000) + "}"),
                "/value/0");
  expectRefused(post(base + "/backend", "{\"name\": \"rig\", \"options\": {\"address\": " + nested(1000) + "}}"),
                "/options/address/0");
  expectRefused(post(base + "/command", nested(100000)), "/0/0");
  expectUp();
  // The session is untouched and still takes commands.
  HttpResult ok = post(base + "/command", R"({"cmd": "set_param", "name": "k", "value": 3})");
  EXPECT_EQ(ok.status, 200) << ok.body;
  server_->api().sessions().remove(id);
}

TEST_F(JsonDepth, SixtyFourLevelsStillParse) {
  // Depth 64 is accepted by the parser (the request fails later, for its content, not its depth).
  HttpResult r = post("/api/sessions", "{\"params\": " + nested(63) + "}");
  EXPECT_EQ(r.status, 400) << r.body;
  EXPECT_EQ(r.body.find("deeper than"), std::string::npos) << r.body;
  expectUp();
}
