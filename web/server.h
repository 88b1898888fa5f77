#pragma once
// The HTTP + WebSocket server (civetweb): turns requests into web::Request for the Api, streams each
// session's state to its WebSocket clients, and expires idle sessions.
#include "web/api.h"

#include <memory>
#include <string>

struct mg_context;

namespace lcnp::web {

class Server {
 public:
  /// Throws InputError when the options are unsafe (a non-loopback bind without a token).
  explicit Server(ServerOptions opt);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  /// Starts listening; throws std::runtime_error when the port cannot be bound.
  void start();
  void stop();
  /// The port actually bound (the ephemeral one when the options said 0).
  int port() const { return port_; }
  /// e.g. "http://127.0.0.1:8080/".
  std::string url() const;
  Api& api() { return *api_; }
  /// WebSocket clients connected now.
  size_t webSocketClients() const;

  struct Impl;  // civetweb callbacks reach it through the cbdata pointer

 private:
  void wakeListener() const;
  ServerOptions opt_;
  std::unique_ptr<Api> api_;
  std::unique_ptr<Impl> impl_;
  mg_context* ctx_ = nullptr;
  int port_ = 0;
};

} // namespace lcnp::web
