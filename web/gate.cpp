#include "web/gate.h"

#include <algorithm>
#include <cctype>

namespace lcnp::web {

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

bool contains(const std::vector<std::string>& v, const std::string& x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

bool isApi(const std::string& path) { return path == "/api" || path.rfind("/api/", 0) == 0; }

// GET, HEAD and OPTIONS change nothing (the API keeps to that); everything else may.
bool stateChanging(const std::string& method) { return method != "GET" && method != "HEAD" && method != "OPTIONS"; }

GateVerdict refuse(int status, std::string why) {
  GateVerdict v;
  v.status = status;
  v.why = std::move(why);
  return v;
}

// Same origin (scheme://Host of this request, scheme http: the server speaks no TLS) or listed.
bool originAllowed(const GateOptions& opt, const std::string& origin, const std::string& host_header) {
  if (contains(opt.origins, origin)) return true;
  return origin != "null" && lower(origin) == "http://" + lower(host_header);
}

bool tokenMatches(const GateOptions& opt, const GateRequest& r) {
  if (opt.token.empty()) return true;
  const std::string bearer = "Bearer ";
  if (r.authorization && r.authorization->rfind(bearer, 0) == 0 &&
      constantTimeEqual(trim(r.authorization->substr(bearer.size())), opt.token))
    return true;
  if (r.lcnp_token && constantTimeEqual(trim(*r.lcnp_token), opt.token)) return true;
  if (!r.websocket) return false;
  // A browser cannot set headers on a WebSocket upgrade: there the token may ride in the query.
  size_t pos = 0;
  while (pos <= r.query.size()) {
    size_t amp = r.query.find('&', pos);
    if (amp == std::string::npos) amp = r.query.size();
    const std::string kv = r.query.substr(pos, amp - pos);
    if (kv.rfind("token=", 0) == 0 && constantTimeEqual(kv.substr(6), opt.token)) return true;
    pos = amp + 1;
  }
  return false;
}

} // namespace

bool constantTimeEqual(const std::string& a, const std::string& b) {
  if (a.size() != b.size() || b.empty()) return false;
  unsigned char d = 0;
  for (size_t i = 0; i < a.size(); ++i) d |= static_cast<unsigned char>(a[i] ^ b[i]);
  return d == 0;
}

std::optional<std::string> hostName(const std::string& host_header) {
  const std::string h = trim(host_header);
  std::string name, port;
  if (!h.empty() && h.front() == '[') {
    const size_t close = h.find(']');
    if (close == std::string::npos) return std::nullopt;
    name = h.substr(1, close - 1);
    const std::string rest = h.substr(close + 1);
    if (!rest.empty()) {
      if (rest.front() != ':') return std::nullopt;
      port = rest.substr(1);
    }
  } else {
    const size_t colon = h.find(':');
    name = h.substr(0, colon);
    if (colon != std::string::npos) port = h.substr(colon + 1);
    if (colon != std::string::npos && port.empty()) return std::nullopt;
  }
  if (name.empty() || port.size() > 5 || !std::all_of(port.begin(), port.end(), [](unsigned char c) { return std::isdigit(c); }))
    return std::nullopt;
  for (unsigned char c : name)
    if (!(std::isalnum(c) || c == '.' || c == '-' || c == ':' || c == '_')) return std::nullopt;
  return lower(name);
}

GateVerdict checkRequest(const GateOptions& opt, const GateRequest& r) {
  // 1. Host: a DNS-rebinding page reaches us under its own name; only our addresses (and localhost) pass.
  if (!r.host) return refuse(403, "missing Host header");
  const std::optional<std::string> name = hostName(*r.host);
  if (!name || !contains(opt.hosts, *name))
    return refuse(403, "Host '" + *r.host + "' is not an address this server is bound to (use the printed URL, "
                       "or start it with --allow-host NAME)");

  const bool api = isApi(r.path);
  const bool has_origin = r.origin.has_value();
  const bool origin_ok = has_origin && originAllowed(opt, *r.origin, *r.host);

  // 2. CORS preflight: answered here (civetweb's own answer would be a wildcard); CORS headers only
  // for an allowed origin.
  if (r.method == "OPTIONS") {
    if (!has_origin || !r.preflight_method) {
      GateVerdict v;
      v.status = 204;
      v.headers["Allow"] = "GET, HEAD, POST, DELETE, OPTIONS";
      return v;
    }
    if (!origin_ok) return refuse(403, "cross-origin requests from '" + *r.origin + "' are not allowed (start the server with --allow-origin ORIGIN)");
    GateVerdict v;
    v.status = 204;
    v.headers["Access-Control-Allow-Origin"] = *r.origin;
    v.headers["Access-Control-Allow-Methods"] = "GET, HEAD, POST, DELETE";
    v.headers["Access-Control-Allow-Headers"] = "Authorization, Content-Type, X-LCNP-Token";
    v.headers["Access-Control-Max-Age"] = "600";
    v.headers["Vary"] = "Origin";
    return v;
  }

  // 3. Origin: a state-changing request, a WebSocket upgrade or any /api request that carries an
  // Origin must carry ours (or a listed one). "null" (sandboxed frames, file: pages) is foreign.
  // No Origin at all is a non-browser client (curl, the CLI, scripts): browsers send Origin on every
  // cross-origin POST/DELETE and on every WebSocket upgrade, so its absence cannot be forced by a page.
  if (has_origin && !origin_ok && (stateChanging(r.method) || r.websocket || api))
    return refuse(403, "Origin '" + *r.origin + "' is not this server's (" + "http://" + *r.host +
                           "): cross-site requests are refused (start the server with --allow-origin ORIGIN)");

  // 4. The token, on every /api request (the page and its scripts load without it).
  if (api && !tokenMatches(opt, r)) {
    GateVerdict v = refuse(401, r.websocket ? "missing or wrong token: open the WebSocket with ?token=<token> or send "
                                              "'Authorization: Bearer <token>'"
                                            : "missing or wrong token: send 'Authorization: Bearer <token>' or "
                                              "'X-LCNP-Token: <token>' (the token is in the URL lcnp serve printed)");
    v.headers["WWW-Authenticate"] = "Bearer";
    return v;
  }

  // 5. JSON bodies say so: a page may POST text/plain, form or multipart data cross-site without a
  // preflight, but never application/json.
  if (api && stateChanging(r.method) && (r.has_body || r.content_type)) {
    const std::string ct = r.content_type ? lower(trim(r.content_type->substr(0, r.content_type->find(';')))) : "";
    if (ct != "application/json")
      return refuse(415, "a request body must be JSON sent with 'Content-Type: application/json' (got " +
                             (r.content_type ? "'" + *r.content_type + "'" : std::string("none")) + ")");
  }

  GateVerdict v;
  if (has_origin && origin_ok && lower(*r.origin) != "http://" + lower(*r.host)) {
    v.headers["Access-Control-Allow-Origin"] = *r.origin;  // a listed foreign origin may read the answer
    v.headers["Vary"] = "Origin";
  }
  return v;
}

} // namespace lcnp::web
