#include "web/server.h"

#include "core/util/error.h"
#include "web/gate.h"

#include <arpa/inet.h>
#include <dirent.h>
#include <ifaddrs.h>
#include <net/if.h>
#include <civetweb.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>
#include <tuple>
#include <vector>

namespace lcnp::web {

using nlohmann::json;

namespace {

const char* reasonPhrase(int s) {
  switch (s) {
    case 200: return "OK";
    case 201: return "Created";
    case 202: return "Accepted";
    case 204: return "No Content";
    case 400: return "Bad Request";
    case 401: return "Unauthorized";
    case 403: return "Forbidden";
    case 404: return "Not Found";
    case 405: return "Method Not Allowed";
    case 409: return "Conflict";
    case 413: return "Payload Too Large";
    case 415: return "Unsupported Media Type";
    case 429: return "Too Many Requests";
    case 503: return "Service Unavailable";
    default: return s >= 500 ? "Internal Server Error" : "";
  }
}

using Clock = std::chrono::steady_clock;

// One WebSocket client. The ticker decides what to send and leaves it in the client's outbox; the
// client's own writer thread writes it, so a client that stops reading blocks only its own writer
// (docs/web-api.md "Security", "A WebSocket client that stops reading").
struct WsClient {
  mg_connection* conn = nullptr;
  std::string session_id;
  std::shared_ptr<SessionEntry> entry;
  // What it was last sent (the ticker's own).
  uint64_t last_version = ~uint64_t(0);
  Clock::time_point last_sent{};
  std::string last_backend;  // the backend status last sent (a rig's changes without a new snapshot)
  // The outbox and the writer's state, guarded by mu.
  std::mutex mu;
  std::condition_variable cv;
  std::string state;  // the newest state frame not yet written ("" = none); a newer one replaces it
  std::deque<std::pair<int, std::string>> messages;  // replies and notices in order: (opcode, payload)
  std::optional<Clock::time_point> writing_since;    // the write in progress began then
  int fd = -1;           // its socket, to end a stalled client (-1: not found)
  bool closing = false;  // no more frames: the session was deleted, or the client stalled or broke
  bool stop = false;     // the connection is closing: the writer ends
  std::thread writer;

  // Ends the connection (under mu): its worker's read sees end-of-file, its writer's write fails.
  // Only before wsClose (stop): civetweb closes the socket after wsClose, and the number is reused.
  void shutdownLocked() {
    closing = true;
    state.clear();
    messages.clear();
    if (fd >= 0 && !stop) ::shutdown(fd, SHUT_RDWR);
  }
};

// Replies and notices a client may leave unread before it counts as stalled.
constexpr size_t kMaxQueuedMessages = 64;
// SO_SNDBUF of a WebSocket (the kernel doubles it: 256 KiB, about 20 running-state frames of 12 KB).
constexpr int kWsSendBuffer = 128 * 1024;

// The socket of a server connection: civetweb 1.15 has no call that closes one from another thread,
// so a stalled client is ended by shutting down its socket, found here by its address pair.
int socketOf(const mg_connection* c, int server_port) {
  const mg_request_info* ri = mg_get_request_info(c);
  DIR* dir = ::opendir("/proc/self/fd");
  if (!dir) return -1;
  int found = -1;
  while (dirent* e = ::readdir(dir)) {
    const int fd = std::atoi(e->d_name);
    sockaddr_storage local{}, peer{};
    socklen_t ll = sizeof local, pl = sizeof peer;
    if (e->d_name[0] < '0' || e->d_name[0] > '9' || ::getsockname(fd, reinterpret_cast<sockaddr*>(&local), &ll) != 0 ||
        ::getpeername(fd, reinterpret_cast<sockaddr*>(&peer), &pl) != 0 || local.ss_family != peer.ss_family)
      continue;
    char addr[INET6_ADDRSTRLEN] = "";
    int lport = 0, pport = 0;
    if (peer.ss_family == AF_INET) {
      const auto& l4 = reinterpret_cast<const sockaddr_in&>(local);
      const auto& p4 = reinterpret_cast<const sockaddr_in&>(peer);
      lport = ntohs(l4.sin_port), pport = ntohs(p4.sin_port);
      ::inet_ntop(AF_INET, &p4.sin_addr, addr, sizeof addr);
    } else if (peer.ss_family == AF_INET6) {
      const auto& l6 = reinterpret_cast<const sockaddr_in6&>(local);
      const auto& p6 = reinterpret_cast<const sockaddr_in6&>(peer);
      lport = ntohs(l6.sin6_port), pport = ntohs(p6.sin6_port);
      ::inet_ntop(AF_INET6, &p6.sin6_addr, addr, sizeof addr);
    }
    if (lport == server_port && pport == int(ri->remote_port) && std::strcmp(addr, ri->remote_addr) == 0) {
      found = fd;
      break;
    }
  }
  ::closedir(dir);
  return found;
}

// The writer thread of one client: the queued messages first, then the newest state.
void writeLoop(WsClient& cl) {
  std::unique_lock<std::mutex> l(cl.mu);
  while (true) {
    cl.cv.wait(l, [&] { return cl.stop || !cl.messages.empty() || !cl.state.empty(); });
    if (cl.stop) return;
    int opcode = MG_WEBSOCKET_OPCODE_TEXT;
    std::string frame;
    if (!cl.messages.empty()) {
      std::tie(opcode, frame) = std::move(cl.messages.front());
      cl.messages.pop_front();
    } else {
      frame.swap(cl.state);
    }
    cl.writing_since = Clock::now();
    l.unlock();
    const int n = mg_websocket_write(cl.conn, opcode, frame.data(), frame.size());
    l.lock();
    cl.writing_since.reset();
    if (n <= 0) cl.shutdownLocked();  // a failed write may leave half a frame: the stream is over
  }
}

// "/api/sessions/<id>/ws" → id, or "".
std::string wsSessionId(const std::string& path) {
  const std::string pre = "/api/sessions/", suf = "/ws";
  if (path.size() <= pre.size() + suf.size() || path.rfind(pre, 0) != 0 ||
      path.compare(path.size() - suf.size(), suf.size(), suf) != 0)
    return "";
  std::string id = path.substr(pre.size(), path.size() - pre.size() - suf.size());
  return id.find('/') == std::string::npos ? id : "";
}

std::optional<std::string> header(const mg_connection* c, const char* name) {
  const char* v = mg_get_header(c, name);
  return v ? std::optional<std::string>(v) : std::nullopt;
}

// What the gate looks at, from civetweb's parse of the request line and headers.
GateRequest gateRequest(const mg_connection* c, bool websocket) {
  const mg_request_info* ri = mg_get_request_info(c);
  GateRequest g;
  g.method = ri->request_method ? ri->request_method : "";
  g.path = ri->local_uri_raw ? ri->local_uri_raw : (ri->local_uri ? ri->local_uri : "/");
  g.query = ri->query_string ? ri->query_string : "";
  g.websocket = websocket;
  const std::optional<std::string> te = header(c, "Transfer-Encoding");
  g.has_body = ri->content_length > 0 || (te && te->find("chunked") != std::string::npos);
  g.host = header(c, "Host");
  g.origin = header(c, "Origin");
  g.content_type = header(c, "Content-Type");
  g.authorization = header(c, "Authorization");
  g.lcnp_token = header(c, "X-LCNP-Token");
  g.preflight_method = header(c, "Access-Control-Request-Method");
  return g;
}

// One write of the status line, headers and body (a split header/body meets Nagle + delayed ACK).
void writeResponse(mg_connection* c, const Response& resp, bool head_only, bool close_after) {
  std::string head = "HTTP/1.1 " + std::to_string(resp.status) + " " + reasonPhrase(resp.status) + "\r\n";
  if (resp.status != 204) {
    head += "Content-Type: " + resp.content_type + "\r\n";
    head += "Content-Length: " + std::to_string(resp.body.size()) + "\r\n";
  }
  for (const auto& [k, v] : resp.headers) head += k + ": " + v + "\r\n";
  head += close_after ? "Connection: close\r\n" : "Connection: keep-alive\r\n";
  head += "\r\n";
  if (!head_only && resp.status != 204) head += resp.body;
  mg_write(c, head.data(), head.size());
}

// The gate's answer (a refusal, or a preflight's) as a response.
Response verdictResponse(const GateVerdict& v) {
  Response resp = v.why.empty() ? Response{} : errorResponse(v.status, v.why);
  resp.status = v.status;
  for (const auto& [k, val] : v.headers) resp.headers[k] = val;
  return resp;
}

// The names a Host header may carry: the bound address (every interface's for a wildcard bind),
// localhost, and --allow-host names.
std::vector<std::string> allowedHosts(const ServerOptions& opt) {
  std::vector<std::string> hosts = {"localhost"};
  std::string bind = opt.bind;
  if (bind.size() > 2 && bind.front() == '[' && bind.back() == ']') bind = bind.substr(1, bind.size() - 2);
  if (bind == "localhost") hosts.push_back("127.0.0.1");
  if (bind == "0.0.0.0" || bind == "::") {
    ifaddrs* list = nullptr;
    if (::getifaddrs(&list) == 0) {
      for (ifaddrs* a = list; a; a = a->ifa_next) {
        if (!a->ifa_addr) continue;
        char buf[INET6_ADDRSTRLEN] = "";
        if (a->ifa_addr->sa_family == AF_INET)
          ::inet_ntop(AF_INET, &reinterpret_cast<sockaddr_in*>(a->ifa_addr)->sin_addr, buf, sizeof buf);
        else if (a->ifa_addr->sa_family == AF_INET6)
          ::inet_ntop(AF_INET6, &reinterpret_cast<sockaddr_in6*>(a->ifa_addr)->sin6_addr, buf, sizeof buf);
        if (*buf) hosts.push_back(buf);
      }
      ::freeifaddrs(list);
    }
  } else if (auto n = hostName(bind)) {
    hosts.push_back(*n);
  }
  for (const std::string& h : opt.allow_hosts)
    if (auto n = hostName(h)) hosts.push_back(*n);
  return hosts;
}

} // namespace

struct Server::Impl {
  Server* self = nullptr;
  GateOptions gate;
  mutable std::mutex ws_mu;  // held only to look clients up, never while writing
  std::map<const mg_connection*, std::shared_ptr<WsClient>> clients;  // guarded by ws_mu
  std::mutex tick_mu;
  std::condition_variable tick_cv;
  bool stopping = false;
  std::thread ticker;

  static std::string text(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

  // Queues a reply or notice; a client that leaves too many unread counts as stalled and is ended.
  static void post(WsClient& cl, int opcode, std::string payload) {
    std::lock_guard<std::mutex> g(cl.mu);
    if (cl.closing) return;
    if (cl.messages.size() >= kMaxQueuedMessages) return cl.shutdownLocked();
    cl.messages.emplace_back(opcode, std::move(payload));
    cl.cv.notify_one();
  }

  // Replaces the client's unsent state frame (only the newest state matters).
  static void postState(WsClient& cl, SessionEntry& e) {
    std::string frame = "{\"state\":" + e.stateBody() + ",\"type\":\"state\"}";
    std::lock_guard<std::mutex> g(cl.mu);
    if (cl.closing) return;
    cl.state = std::move(frame);
    cl.cv.notify_one();
  }

  // Ends a client whose frame has not left within the send deadline (its reader stopped).
  void closeIfStalled(WsClient& cl, Clock::time_point now) {
    const auto deadline = std::chrono::milliseconds(std::max(1, self->api_->options().ws_send_timeout_ms));
    std::lock_guard<std::mutex> g(cl.mu);
    if (cl.writing_since && now - *cl.writing_since > deadline) cl.shutdownLocked();
  }

  std::vector<std::shared_ptr<WsClient>> clientList() {
    std::lock_guard<std::mutex> g(ws_mu);
    std::vector<std::shared_ptr<WsClient>> list;
    for (auto& [conn, cl] : clients) list.push_back(cl);
    return list;
  }

  // Streams the state: on every change, and at ≥ 30 Hz while a run goes; ends stalled clients;
  // expires idle sessions. It never writes to a socket itself.
  void tickLoop() {
    auto last_expire = Clock::now();
    std::unique_lock<std::mutex> l(tick_mu);
    while (!stopping) {
      tick_cv.wait_for(l, std::chrono::milliseconds(15));
      if (stopping) break;
      l.unlock();
      const auto now = Clock::now();
      for (const std::shared_ptr<WsClient>& c : clientList()) {
        WsClient& cl = *c;
        closeIfStalled(cl, now);
        if (!self->api_->sessions().get(cl.session_id)) {
          post(cl, MG_WEBSOCKET_OPCODE_TEXT, text({{"type", "closed"}, {"reason", "session deleted"}}));
          post(cl, MG_WEBSOCKET_OPCODE_CONNECTION_CLOSE, "");
          std::lock_guard<std::mutex> g(cl.mu);
          cl.closing = true;
          continue;
        }
        const Session& session = *cl.entry->session;
        auto snap = session.snapshot();
        const bool running = isWorking(snap->status);
        const bool changed = snap->version != cl.last_version;
        const double since = std::chrono::duration<double>(now - cl.last_sent).count();
        // The hardware's status changes on its own (link, heartbeat, arm): sent at up to 10 Hz.
        std::string bs_text = text(session.backendStatus());
        const bool hw_changed = bs_text != cl.last_backend;
        if ((changed && since >= 1.0 / 60) || (running && since >= 1.0 / 32) || (hw_changed && since >= 0.1)) {
          postState(cl, *cl.entry);
          cl.last_version = snap->version;
          cl.last_backend = std::move(bs_text);
          cl.last_sent = now;
        }
      }
      if (now - last_expire > std::chrono::seconds(1)) {
        self->api_->sessions().expire();
        last_expire = now;
      }
      l.lock();
    }
  }

  static int httpHandler(mg_connection* c, void* cb) {
    auto* impl = static_cast<Impl*>(cb);
    const ServerOptions& opt = impl->self->api_->options();
    const mg_request_info* ri = mg_get_request_info(c);
    const GateRequest g = gateRequest(c, false);
    const GateVerdict v = checkRequest(impl->gate, g);
    if (!v.pass()) {  // refused (or a preflight answered) before the body is read: the connection closes
      const Response resp = verdictResponse(v);
      writeResponse(c, resp, g.method == "HEAD", v.status != 204);
      return resp.status;
    }
    Request r;
    r.method = g.method;
    r.path = g.path;
    r.query = g.query;
    // The gate checked the token (header or X-LCNP-Token); the Api sees it in its one form.
    r.authorization = opt.token.empty() ? g.authorization.value_or("") : "Bearer " + opt.token;
    bool close_after = false;
    if (ri->content_length > static_cast<long long>(opt.max_body)) {
      r.body_too_large = true;
      close_after = true;  // the body is left unread
    } else {
      char buf[16384];
      while (true) {
        const int n = mg_read(c, buf, sizeof buf);
        if (n <= 0) break;
        r.body.append(buf, size_t(n));
        if (r.body.size() > opt.max_body) {  // chunked bodies have no length up front
          r.body_too_large = true;
          r.body.clear();
          close_after = true;
          break;
        }
      }
    }
    Response resp = impl->self->api_->handle(r);
    for (const auto& [k, val] : v.headers) resp.headers[k] = val;  // CORS for a listed origin
    writeResponse(c, resp, r.method == "HEAD", close_after);
    return resp.status;
  }

  // Refuses the upgrade with an HTTP answer the client can read (civetweb only drops it).
  static int refuseWs(const mg_connection* c, const Response& resp) {
    writeResponse(const_cast<mg_connection*>(c), resp, false, true);
    return 1;
  }

  static int wsConnect(const mg_connection* c, void* cb) {
    auto* impl = static_cast<Impl*>(cb);
    const GateRequest g = gateRequest(c, true);
    const GateVerdict v = checkRequest(impl->gate, g);
    if (!v.pass()) return refuseWs(c, verdictResponse(v));
    const std::string id = wsSessionId(g.path);
    auto entry = impl->self->api_->sessions().get(id);
    if (id.empty() || !entry) return refuseWs(c, errorResponse(404, "unknown session '" + id + "'"));
    std::lock_guard<std::mutex> lock(impl->ws_mu);
    // Each open WebSocket holds a worker thread: a cap keeps workers free for HTTP (the E-STOP above all).
    const size_t cap = size_t(std::max(1, impl->self->api_->options().max_ws_clients));
    if (impl->clients.size() >= cap)
      return refuseWs(c, errorResponse(503, "too many WebSocket clients (" + std::to_string(cap) +
                                                "); close one, or poll GET .../state"));
    auto cl = std::make_shared<WsClient>();
    cl->conn = const_cast<mg_connection*>(c);
    cl->session_id = id;
    cl->entry = entry;
    impl->clients[c] = std::move(cl);  // the ticker queues its first state; the writer starts once upgraded
    return 0;
  }

  static void wsReady(mg_connection* c, void* cb) {
    auto* impl = static_cast<Impl*>(cb);
    std::shared_ptr<WsClient> cl = impl->find(c);
    if (!cl) return;
    const int fd = socketOf(c, impl->self->port_);
    // A bounded kernel send buffer (the default autotunes to 4 MB, 10 s of frames): a reader that
    // falls behind sees frames at most a few hundred ms old, and a stalled one is noticed within 1 s.
    const int sndbuf = kWsSendBuffer;
    if (fd >= 0) ::setsockopt(fd, SOL_SOCKET, SO_SNDBUF, &sndbuf, sizeof sndbuf);
    std::lock_guard<std::mutex> g(cl->mu);
    cl->fd = fd;
    cl->writer = std::thread(writeLoop, std::ref(*cl));
  }

  std::shared_ptr<WsClient> find(const mg_connection* c) {
    std::lock_guard<std::mutex> g(ws_mu);
    auto it = clients.find(c);
    return it == clients.end() ? nullptr : it->second;
  }

  // A text frame is one JSON command, as POST /command; the reply is {"type": "result"|"error", ...}.
  static int wsData(mg_connection* c, int bits, char* data, size_t len, void* cb) {
    auto* impl = static_cast<Impl*>(cb);
    const int opcode = bits & 0xf;
    if (opcode == MG_WEBSOCKET_OPCODE_CONNECTION_CLOSE) return 0;
    if (opcode != MG_WEBSOCKET_OPCODE_TEXT) return 1;  // pings and binary frames are ignored
    std::shared_ptr<WsClient> cl = impl->find(c);
    if (!cl) return 0;
    Request r;
    r.method = "POST";
    r.path = "/api/sessions/" + cl->session_id + "/command";
    r.body.assign(data, len);
    r.body_too_large = len > impl->self->api_->options().max_body;
    if (r.body_too_large) r.body.clear();
    r.authorization = "Bearer " + impl->self->api_->options().token;  // authorized at connect
    const Response resp = impl->self->api_->handle(r);
    json body = json::parse(resp.body, nullptr, false);
    json reply = resp.status < 300 ? json{{"type", "result"}, {"result", body}}
                                   : json{{"type", "error"}, {"status", resp.status}, {"error", body.value("error", "")}};
    post(*cl, MG_WEBSOCKET_OPCODE_TEXT, text(reply));
    return 1;
  }

  // The connection ends (civetweb closes the socket after this returns): the writer is stopped and
  // joined first; a write still blocked on the socket is ended by shutting the socket down.
  static void wsClose(const mg_connection* c, void* cb) {
    auto* impl = static_cast<Impl*>(cb);
    std::shared_ptr<WsClient> cl;
    {
      std::lock_guard<std::mutex> g(impl->ws_mu);
      auto it = impl->clients.find(c);
      if (it == impl->clients.end()) return;
      cl = std::move(it->second);
      impl->clients.erase(it);
    }
    {
      std::lock_guard<std::mutex> g(cl->mu);
      if (cl->writing_since) cl->shutdownLocked();
      cl->stop = true;
    }
    cl->cv.notify_all();
    if (cl->writer.joinable()) cl->writer.join();
  }
};

Server::Server(ServerOptions opt) : opt_(std::move(opt)) {
  if (!isLoopback(opt_.bind) && opt_.token.empty())
    throw InputError("", "--bind", "binding " + opt_.bind + " (reachable from other machines) needs --token");
  if (opt_.port < 0 || opt_.port > 65535) throw InputError("", "--port", "must be in [0, 65535]");
  api_ = std::make_unique<Api>(opt_);
  impl_ = std::make_unique<Impl>();
  impl_->self = this;
  impl_->gate.hosts = allowedHosts(opt_);
  impl_->gate.origins = opt_.allow_origins;
  impl_->gate.token = opt_.token;
}

Server::~Server() { stop(); }

void Server::start() {
  if (ctx_) return;
  const bool v6 = opt_.bind.find(':') != std::string::npos && opt_.bind.front() != '[';
  const std::string host = v6 ? "[" + opt_.bind + "]" : (opt_.bind == "localhost" ? "127.0.0.1" : opt_.bind);
  const std::string ports = host + ":" + std::to_string(opt_.port);
  // Workers: every open WebSocket holds one (at most max_ws_clients), the rest serve HTTP; at least
  // 32 stay for HTTP so the E-STOP and state requests never wait behind the streams.
  const std::string threads = std::to_string(std::max(opt_.threads, std::max(1, opt_.max_ws_clients) + 32));
  const std::string timeout = std::to_string(std::max(100, opt_.request_timeout_ms));
  // civetweb answers CORS preflights itself with "Access-Control-Allow-Origin: *" unless these are
  // empty; the gate answers them instead (no wildcard, only for allowed origins).
  const char* options[] = {"listening_ports", ports.c_str(), "num_threads", threads.c_str(),
                           "enable_keep_alive", "yes", "request_timeout_ms", timeout.c_str(),
                           "websocket_timeout_ms", "3600000",
                           "access_control_allow_origin", "", "access_control_allow_methods", "",
                           "access_control_allow_headers", "", nullptr};
  mg_callbacks cbs;
  std::memset(&cbs, 0, sizeof cbs);
  cbs.log_message = [](const mg_connection*, const char*) { return 1; };  // quiet; errors go to the client
  ctx_ = mg_start(&cbs, nullptr, options);
  if (!ctx_) throw std::runtime_error("cannot listen on " + ports + " (port in use or bad address)");
  mg_set_request_handler(ctx_, "/", &Impl::httpHandler, impl_.get());
  mg_set_websocket_handler(ctx_, "/api/sessions/", &Impl::wsConnect, &Impl::wsReady, &Impl::wsData, &Impl::wsClose,
                           impl_.get());
  mg_server_port sp[4];
  const int n = mg_get_server_ports(ctx_, 4, sp);
  port_ = n > 0 ? sp[0].port : opt_.port;
  impl_->stopping = false;
  impl_->ticker = std::thread([this] { impl_->tickLoop(); });
}

void Server::stop() {
  if (!ctx_) return;
  {
    std::lock_guard<std::mutex> l(impl_->tick_mu);
    impl_->stopping = true;
  }
  impl_->tick_cv.notify_all();
  if (impl_->ticker.joinable()) impl_->ticker.join();
  for (auto& e : api_->sessions().list()) e->session->cancel();  // unblocks requests waiting on runs
  // civetweb's listener polls with a 2 s quantum before it sees the stop flag; a connection wakes it.
  std::atomic<bool> stopped{false};
  std::thread stopper([ctx = ctx_, &stopped] { mg_stop(ctx); stopped = true; });
  for (int i = 0; i < 400 && !stopped; ++i) {  // bounded: mg_stop ends by itself within 2 s anyway
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    wakeListener();
  }
  stopper.join();
  ctx_ = nullptr;
  std::lock_guard<std::mutex> g(impl_->ws_mu);
  impl_->clients.clear();  // an upgrade that failed after wsConnect never reached wsClose (it has no writer)
}

void Server::wakeListener() const {
  const bool v6 = opt_.bind.find(':') != std::string::npos;
  const int fd = ::socket(v6 ? AF_INET6 : AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return;
  if (v6) {
    sockaddr_in6 a{};
    a.sin6_family = AF_INET6;
    a.sin6_port = htons(uint16_t(port_));
    a.sin6_addr = in6addr_loopback;
    (void)::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  } else {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(uint16_t(port_));
    if (isLoopback(opt_.bind) || opt_.bind == "0.0.0.0" || ::inet_pton(AF_INET, opt_.bind.c_str(), &a.sin_addr) != 1)
      a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    (void)::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  }
  ::close(fd);
}

std::string Server::url() const {
  const bool v6 = opt_.bind.find(':') != std::string::npos && opt_.bind.front() != '[';
  const std::string host = v6 ? "[" + opt_.bind + "]" : opt_.bind;
  return "http://" + host + ":" + std::to_string(port_) + "/";
}

size_t Server::webSocketClients() const {
  std::lock_guard<std::mutex> g(impl_->ws_mu);
  return impl_->clients.size();
}

} // namespace lcnp::web
