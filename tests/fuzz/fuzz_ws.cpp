// WebSocket messages: what web/server.cpp's wsData does with a text frame — the frame as the body of
// POST /api/sessions/ID/command, and the answer wrapped as {"type": "result" | "error", ...} — then
// the reply must encode (a reason quoting bytes that are not UTF-8 must not throw in dump()).
#include "api_harness.h"

using namespace lcnp;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static fuzz::ApiHarness h;
  web::Request r;
  r.method = "POST";
  r.path = "/api/sessions/" + h.id + "/command";
  r.body = fuzz::text(data, size);
  if (fuzz::unsafeForFuzzing(r.body)) return -1;
  r.body_too_large = size > h.api.options().max_body;
  if (r.body_too_large) r.body.clear();
  web::Response resp;
  try {
    resp = h.api.handle(r);
  } catch (const std::exception& e) {
    fuzz::finding(std::string("Api::handle threw: ") + e.what());
  }
  h.check(r, resp);
  const nlohmann::json body = nlohmann::json::parse(resp.body, nullptr, false);
  const nlohmann::json reply =
      resp.status < 300 ? nlohmann::json{{"type", "result"}, {"result", body}}
                        : nlohmann::json{{"type", "error"}, {"status", resp.status},
                                         {"error", body.is_object() ? body.value("error", "") : ""}};
  try {
    (void)reply.dump();
  } catch (const std::exception& e) {
    fuzz::finding(std::string("the WebSocket reply does not encode: ") + e.what());
  }
  return 0;
}
