// HTTP requests into the API (web/api.h's Api::handle, no sockets): the first byte picks the method,
// the second a route (most with the live session's id; the last ones take the path from the input),
// then "query\n" and the body. Every answer keeps ApiHarness::check's contract.
#include "api_harness.h"

using namespace lcnp;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static fuzz::ApiHarness h;
  if (size < 2) return 0;
  std::string rest = fuzz::text(data + 2, size - 2);
  if (fuzz::unsafeForFuzzing(rest)) return -1;
  static const char* const methods[] = {"GET", "POST", "DELETE", "PUT", "HEAD", "PATCH", "OPTIONS", ""};
  static const char* const subs[] = {"", "/command", "/step", "/plan", "/state", "/slice", "/log", "/context", "/scene",
                                     "/reset", "/facets", "/backend", "/estop", "/camera", "/camera.png",
                                     "/next_segment", "/cancel", "/pause", "/build_cspace", "/ws"};
  static const char* const roots[] = {"/api/health", "/api/scenes", "/api/sessions", "/api/car_scenes", "/api/backends",
                                      "/", "/index.html", "/api/sessions/zzz/state"};
  web::Request r;
  r.method = methods[data[0] % std::size(methods)];
  const size_t nsubs = std::size(subs), nroots = std::size(roots);
  const size_t pick = data[1] % (nsubs + nroots + 1);
  const size_t nl = rest.find('\n');
  std::string head = nl == std::string::npos ? rest : rest.substr(0, nl);
  r.body = nl == std::string::npos ? "" : rest.substr(nl + 1);
  if (pick < nsubs) r.path = "/api/sessions/" + h.id + subs[pick];
  else if (pick < nsubs + nroots) r.path = roots[pick - nsubs];
  else {  // the path itself from the input: "path?query"
    const size_t q = head.find('?');
    r.path = head.substr(0, q);
    head = q == std::string::npos ? "" : head.substr(q + 1);
  }
  r.query = head;
  r.body_too_large = r.body.size() > h.api.options().max_body;
  if (r.body_too_large) r.body.clear();
  web::Response resp;
  try {
    resp = h.api.handle(r);
  } catch (const std::exception& e) {
    fuzz::finding(std::string("Api::handle threw: ") + e.what());
  }
  h.check(r, resp);
  return 0;
}
