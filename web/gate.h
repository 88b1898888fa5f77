#pragma once
// The request gate in front of the Api (docs/web-api.md "Security"): what a web page in a browser must
// not be able to do to a server on this machine. It checks, in order, the Host header (DNS rebinding),
// answers CORS preflights itself, the Origin of state-changing requests and WebSocket upgrades
// (cross-site requests), the token (every /api request), and the Content-Type of JSON bodies (the
// "simple" text/plain cross-site POST). Pure data in and out, so it is tested without sockets.
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace lcnp::web {

struct GateOptions {
  std::vector<std::string> hosts;    // host names a Host header may carry (lower case, no brackets or port)
  std::vector<std::string> origins;  // extra allowed origins, exactly as a browser sends them
  std::string token;                 // "" = no token (only allowed on loopback; see Server)
};

struct GateRequest {
  std::string method;
  std::string path;   // without the query string
  std::string query;  // raw, no '?'
  bool websocket = false;  // an Upgrade: websocket request
  bool has_body = false;   // a Content-Length > 0 or a chunked body
  std::optional<std::string> host, origin, content_type, authorization, lcnp_token;
  std::optional<std::string> preflight_method;  // Access-Control-Request-Method
};

struct GateVerdict {
  int status = 0;     // 0 = pass the request on; else answer it with this status (a refusal or a preflight)
  std::string why;    // the refusal's reason ("" for a preflight answer)
  std::map<std::string, std::string> headers;  // added to the answer (CORS for an allowed cross-origin request)
  bool pass() const { return status == 0; }
};

GateVerdict checkRequest(const GateOptions& opt, const GateRequest& r);

/// "127.0.0.1:8080" → "127.0.0.1", "[::1]:80" → "::1", "Example.COM" → "example.com"; nullopt when malformed.
std::optional<std::string> hostName(const std::string& host_header);

/// Compares without leaking where two secrets differ (the token).
bool constantTimeEqual(const std::string& a, const std::string& b);

} // namespace lcnp::web
