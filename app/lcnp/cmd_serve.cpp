// lcnp serve: the web server for remote headless sessions and the browser client (docs/web-api.md).
#ifdef LCNP_HAVE_WEB
#include "app/lcnp/cli.h"
#include "core/car/car_scene.h"
#include "core/scene/json_read.h"
#include "core/scene/scene_io.h"
#include "core/util/error.h"
#include "core/util/files.h"
#include "core/util/install_dirs.h"
#include "web/csprng.h"
#include "web/server.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <thread>

using namespace lcnp;

namespace {

std::atomic<bool> g_stop{false};
void onServeSignal(int) { g_stop = true; }

int run(const cli::Args& a) {
  if (a.has("--routes-md")) {  // the route table of docs/web-api.md, generated from web/api.cpp's
    std::fputs(web::routesMarkdown().c_str(), stdout);
    return 0;
  }
  web::ServerOptions o;
  o.bind = a.str("--bind", "127.0.0.1");
  const long port = a.integer("--port", 8080);
  if (port < 0 || port > 65535) throw InputError("", "--port", "must be in [0, 65535]");
  o.port = int(port);
  // A token by default, as Jupyter does: on a shared machine any local user (and any process) can
  // reach a loopback port, so the printed URL carrying the token is what grants the API.
  if (a.has("--token") && a.str("--token").empty()) throw InputError("", "--token", "must not be empty (use --no-token)");
  if (a.has("--token") && a.has("--no-token")) throw InputError("", "--no-token", "give --token T or --no-token, not both");
  if (a.has("--no-token") && !web::isLoopback(o.bind))
    throw InputError("", "--no-token", "only allowed with a loopback --bind (127.0.0.1, ::1, localhost), not " + o.bind);
  o.token = a.has("--token") ? a.str("--token") : a.has("--no-token") ? "" : web::randomHex(16);
  if (a.has("--allow-host")) o.allow_hosts = a.flags.at("--allow-host");
  if (a.has("--allow-origin")) o.allow_origins = a.flags.at("--allow-origin");
  for (const std::string& origin : o.allow_origins)
    if (origin == "*") throw InputError("", "--allow-origin", "a wildcard is not allowed: name each origin (scheme://host:port)");
  if (a.has("--threads")) o.threads = int(std::clamp(a.integer("--threads", 256), 16L, 4096L));
  if (a.has("--max-ws-clients")) o.max_ws_clients = int(std::clamp(a.integer("--max-ws-clients", 32), 1L, 1024L));
  o.static_dir = a.str("--static", installedWebDir());  // "" in a build tree: the source tree's
  o.max_sessions = size_t(std::max(1L, a.integer("--max-sessions", 16)));
  o.idle_timeout_s = a.num("--idle-timeout", 30 * 60);
  if (!(o.idle_timeout_s > 0)) throw InputError("", "--idle-timeout", "must be > 0 seconds");
  if (a.has("--scene")) {
    o.default_scene = a.str("--scene");
    // fails early with the list of library names (a car scene is resolved in its own library)
    if (isCarSceneRef(o.default_scene)) resolveCarScenePath(o.default_scene);
    else resolveScenePath(o.default_scene);
  }
  web::Server server(o);  // refuses a non-loopback bind without a token (InputError → exit 2)
  try {
    server.start();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lcnp serve: %s\n", e.what());
    return 1;
  }
  std::string url = server.url();
  if (!o.token.empty()) url += "?token=" + o.token;  // the page reads it, keeps it, and drops it from the address bar
  if (!o.default_scene.empty()) {
    // The first session, so a browser (or curl) has something to drive at once.
    web::Request r;
    r.method = "POST";
    r.path = "/api/sessions";
    r.authorization = "Bearer " + o.token;
    const bool car = isCarSceneRef(o.default_scene);
    const std::vector<std::string> names = car ? listCarScenes() : listEnvironments();
    const bool library = std::find(names.begin(), names.end(), o.default_scene) != names.end();
    nlohmann::json body;
    if (library) body["scene_id"] = o.default_scene;
    else
      body["scene"] = jsonread::parseFile(car ? resolveCarScenePath(o.default_scene) : resolveScenePath(o.default_scene));
    r.body = body.dump();
    web::Response resp = server.api().handle(r);
    if (resp.status != 201) {
      std::fprintf(stderr, "lcnp serve: --scene %s: %s\n", o.default_scene.c_str(), resp.body.c_str());
      return 2;
    }
    std::printf("session %s (%s)\n", jsonread::parseText(resp.body, "answer")["id"].get<std::string>().c_str(), o.default_scene.c_str());
  }
  // Handlers first: a client that reads the URL may signal us at once.
  std::signal(SIGINT, onServeSignal);
  std::signal(SIGTERM, onServeSignal);
  std::printf("LCNP Studio web client: %s\n", url.c_str());
  std::fflush(stdout);
  while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  server.stop();
  std::printf("lcnp serve: stopped\n");
  return 0;
}

cli::Register reg({"serve", "serve the REST/WebSocket API and the browser client (remote headless sessions)",
                   "usage: lcnp serve [--port P] [--bind ADDR] [--token T | --no-token] [--static DIR] [--scene SCENE]\n"
                   "                  [--allow-host NAME]... [--allow-origin ORIGIN]... [--max-sessions N]\n"
                   "                  [--idle-timeout S] [--threads N] [--max-ws-clients N]\n\n"
                   "Serves the API of docs/web-api.md under /api/ and the browser client at /.\n"
                   "  --port P           TCP port (default 8080; 0 = any free port, printed at start)\n"
                   "  --bind ADDR        address to listen on (default 127.0.0.1); a non-loopback address\n"
                   "                     always needs a token\n"
                   "  --token T          the API token (default: a random 128-bit one, printed in the URL);\n"
                   "                     API requests need 'Authorization: Bearer T' or 'X-LCNP-Token: T'\n"
                   "  --no-token         no token (loopback only; any local user can then drive the server)\n"
                   "  --allow-host NAME  accept this Host header name too (repeatable; default: the bound\n"
                   "                     address and localhost)\n"
                   "  --allow-origin O   let pages from origin O (scheme://host:port) call the API (repeatable)\n"
                   "  --static DIR       the browser client's files (default: <prefix>/share/lcnp/web when\n"
                   "                     installed, else the source tree's web/static)\n"
                   "  --scene SCENE      create a first session from this scene file or library name\n"
                   "  --max-sessions N   live sessions at most (default 16; more get 429)\n"
                   "  --idle-timeout S   seconds after which an idle session is dropped (default 1800)\n"
                   "  --threads N        worker threads (default 256; each open connection holds one)\n"
                   "  --max-ws-clients N open WebSockets at most (default 32; more get 503)\n"
                   "  --routes-md        print the API's route table (Markdown, as in docs/web-api.md) and exit\n"
                   "Stops cleanly on Ctrl-C or SIGTERM.",
                   {{"--port", 1}, {"--bind", 1}, {"--token", 1}, {"--static", 1}, {"--scene", 1},
                    {"--max-sessions", 1}, {"--idle-timeout", 1}, {"--no-token", 0}, {"--allow-host", 1},
                    {"--allow-origin", 1}, {"--threads", 1}, {"--max-ws-clients", 1}, {"--routes-md", 0}},
                   run});

} // namespace
#endif
