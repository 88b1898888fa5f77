#pragma once
// The REST API over the Session (docs/web-api.md): routing, authentication, JSON in and out, and
// the static files of the browser client. Pure request → response, no sockets; never throws.
#include "web/http.h"
#include "web/sessions.h"

#include <string>
#include <vector>

namespace lcnp::web {

struct ServerOptions {
  std::string bind = "127.0.0.1";
  int port = 8080;                    // 0 = ephemeral
  std::string token;                  // "" = no authentication (only allowed on loopback)
  std::string static_dir;             // the browser client; "" = the compiled-in web/static
  std::string default_scene;          // scene created by the browser client when it has none ("" = none)
  size_t max_sessions = 16;
  double idle_timeout_s = 30 * 60;
  size_t max_body = 1 << 20;          // bytes
  // The request gate (web/gate.h, docs/web-api.md "Security") and the worker budget.
  std::vector<std::string> allow_hosts;    // Host names accepted besides the bound address and localhost
  std::vector<std::string> allow_origins;  // cross-origin pages allowed to call the API
  int threads = 256;                  // civetweb worker threads (each connection holds one while open)
  int max_ws_clients = 32;            // open WebSockets at most (each holds a worker); more get 503
  int ws_send_timeout_ms = 2000;      // a WebSocket client whose frame has not left within this is closed
  int request_timeout_ms = 10000;     // a request's headers and body must arrive within this
  int max_steps_per_request = 10000;  // bound of POST .../step {"n"}
};

/// True for addresses that only this machine reaches (127.x, ::1, localhost).
bool isLoopback(const std::string& addr);

class Api {
 public:
  explicit Api(ServerOptions opt);
  Response handle(const Request& r);
  /// True when the request carries the token (or none is configured).
  bool authorized(const Request& r) const;
  SessionRegistry& sessions() { return reg_; }
  const ServerOptions& options() const { return opt_; }

 private:
  Response route(const Request& r);
  Response api(const Request& r, const std::string& rest);
  Response sessionRoute(const Request& r, const std::string& id, const std::string& sub);
  Response createSession(const Request& r);
  Response staticFile(const Request& r);

  ServerOptions opt_;
  SessionRegistry reg_;
};

/// The session's state for clients: the Snapshot JSON plus "backend_status" (Session::backendStatus()).
nlohmann::json stateJson(const Session& s, bool with_scene);

/// A JSON error response {"error": why}.
Response errorResponse(int status, const std::string& why);
Response jsonResponse(int status, const nlohmann::json& j);

} // namespace lcnp::web
