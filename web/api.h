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
  int max_steps_per_request = 10000;  // bound of the step command's "n" from a client (the fuzz harness lowers it)
};

class Api;

/// How a route answers: the command's JSON (200), queued work (202 {"ok", "queued"}), a PNG (or the
/// command's JSON when it answers JSON), JSON Lines as a download, or the server's own handler.
enum class Answer { Json, Queued, Image, JsonLines, Server };
const char* answerName(Answer a);  // "json", "queued", "png", "jsonl", "server"

/// One route. A command route runs its Session command (core/session/command.h) with the body (POST)
/// or the query (GET, read by the command's argument schema) as its arguments.
struct Route {
  const char* method;
  const char* path;     // "/api/sessions/{id}/plan"; {id} is a session id
  const char* command;  // the Session command ("" for the server's own routes)
  Answer answer;
  const char* help;     // "" for a command route: the command's help is shown
  Response (Api::*serve)(const Request& r, const std::string& id) = nullptr;  // Answer::Server only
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
  /// Every API route, in the order docs/web-api.md lists them.
  static const std::vector<Route>& routes();

 private:
  Response route(const Request& r);
  Response api(const Request& r);
  Response runCommand(const Route& rt, const Request& r, Session& s, const std::string& id);
  void limitSteps(const nlohmann::json& command) const;
  // the server's own routes
  Response health(const Request& r, const std::string& id);
  Response scenes(const Request& r, const std::string& id);
  Response commands(const Request& r, const std::string& id);
  Response listSessions(const Request& r, const std::string& id);
  Response createSession(const Request& r, const std::string& id);
  Response sessionInfo(const Request& r, const std::string& id);
  Response deleteSession(const Request& r, const std::string& id);
  Response command(const Request& r, const std::string& id);
  Response state(const Request& r, const std::string& id);
  Response webSocketOnly(const Request& r, const std::string& id);
  Response staticFile(const Request& r);

  ServerOptions opt_;
  SessionRegistry reg_;
};

/// The routes as JSON [{method, path, command, answer, help}] (GET /api/commands).
nlohmann::json routesJson();
/// The routes as the Markdown table of docs/web-api.md (`lcnp serve --routes-md`).
std::string routesMarkdown();

/// A JSON error response {"error": why}.
Response errorResponse(int status, const std::string& why);
Response jsonResponse(int status, const nlohmann::json& j);

} // namespace lcnp::web
