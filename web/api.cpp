#include "web/api.h"

#include "core/car/car_scene.h"
#include "core/scene/json_read.h"
#include "core/scene/scene_io.h"
#include "core/util/error.h"
#include "core/util/files.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#ifndef LCNP_WEB_STATIC_DIR
#define LCNP_WEB_STATIC_DIR "web/static"
#endif

namespace lcnp::web {

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

// Thrown inside the routes, turned into a JSON error by handle().
struct HttpError {
  int status;
  std::string why;
};

[[noreturn]] void fail(int status, const std::string& why) { throw HttpError{status, why}; }

std::vector<std::string> splitPath(const std::string& p) {
  std::vector<std::string> parts;
  std::string cur;
  for (char c : p) {
    if (c == '/') {
      if (!cur.empty()) parts.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) parts.push_back(cur);
  return parts;
}

void requireMethod(const Request& r, std::initializer_list<const char*> allowed) {
  std::string list;
  for (const char* m : allowed) {
    if (r.method == m) return;
    list += (list.empty() ? "" : ", ") + std::string(m);
  }
  Response resp;
  throw HttpError{405, "method " + r.method + " not allowed here (allowed: " + list + ")"};
}

std::string allowedFor(const std::string& why) {
  auto p = why.find("(allowed: ");
  if (p == std::string::npos) return "";
  std::string s = why.substr(p + 10);
  if (!s.empty() && s.back() == ')') s.pop_back();
  return s;
}

// The body as a JSON object ({} when empty).
json parseBody(const Request& r) {
  if (r.body.find_first_not_of(" \t\r\n") == std::string::npos) return json::object();
  json j;
  try {
    j = jsonread::parseText(r.body, "");
  } catch (const InputError& e) {
    fail(400, formatInputError("", e.json_path, e.reason));
  }
  if (!j.is_object()) fail(400, "the request body must be a JSON object, not " + std::string(j.type_name()));
  return j;
}

bool constantTimeEquals(const std::string& a, const std::string& b) {
  unsigned char d = a.size() == b.size() ? 0 : 1;
  for (size_t i = 0; i < a.size(); ++i) d |= static_cast<unsigned char>(a[i] ^ b[i % (b.empty() ? 1 : b.size())]);
  return d == 0 && !b.empty();
}

bool isLibraryScene(const std::string& name) {
  auto names = listEnvironments();
  return std::find(names.begin(), names.end(), name) != names.end();
}

std::string joinNames(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& n : v) s += (s.empty() ? "" : ", ") + n;
  return s;
}

// The car scenes a remote client may name: assets/car/ less the names a pushing environment also
// has (those win, as in isCarSceneRef).
std::vector<std::string> libraryCarScenes() {
  const auto envs = listEnvironments();
  std::vector<std::string> out;
  for (const std::string& n : listCarScenes())
    if (std::find(envs.begin(), envs.end(), n) == envs.end()) out.push_back(n);
  return out;
}

bool isLibraryCarScene(const std::string& name) {
  auto names = libraryCarScenes();
  return std::find(names.begin(), names.end(), name) != names.end();
}

// the point robot's scenes of chapter 1 (core/point/point_domain.h), as the Session names them
std::vector<std::string> pointScenes() { return {"point:fig1-3", "point:fig1-4b"}; }

std::string availableScenes() {
  return "scenes: " + joinNames(listEnvironments()) + "; car scenes: " + joinNames(libraryCarScenes()) +
         "; point scenes: " + joinNames(pointScenes());
}

json sessionSummary(const SessionEntry& e) {
  auto snap = e.session->snapshot();
  const double idle = std::chrono::duration<double>(std::chrono::steady_clock::now() - e.last_used).count();
  json name = snap->scene       ? json(snap->scene->name)
              : snap->car_scene ? json(snap->car_scene->name)
              : snap->point_scene ? json("point:" + snap->point_scene_name)
                                  : json();
  return {{"id", e.id}, {"domain", domainName(snap->domain)}, {"scene", name}, {"task", snap->task_id},
          {"status", statusName(snap->status)}, {"version", snap->version}, {"idle_s", idle}};
}

// A remote client may load library scenes by name only (it must not make the server read
// arbitrary files): the name becomes the library file; anything else is a 404.
json remoteCommand(const json& command) {
  json c = command;
  const std::string cmd = c.value("cmd", std::string());
  if ((cmd == "load" || cmd == "load_car") && c.contains("path") && !c.contains("scene")) {
    if (!c["path"].is_string()) fail(400, cmd + " needs \"scene\" (object) or \"path\" (library name)");
    const std::string name = c["path"].get<std::string>();
    const bool push = cmd == "load" && isLibraryScene(name);
    const auto points = pointScenes();
    if (cmd == "load" && std::find(points.begin(), points.end(), name) != points.end()) return c;  // not a file
    if (!push && !isLibraryCarScene(name)) fail(404, "unknown library scene '" + name + "' (" + availableScenes() + ")");
    if (!push) {
      c["cmd"] = "load_car";
      c["path"] = carLibraryPath(name);
    }
  }
  return c;
}

// A query string as a command's arguments, read by its schema: numbers, whole numbers, bools
// (0, 1, true, false) and strings; keys the command does not take (a token, a cache buster) are left out.
json queryArgs(const std::string& query, const CommandSpec& spec) {
  json args = json::object();
  for (const ArgSpec& a : spec.args) {
    bool has = false;
    const std::string v = queryParam(query, a.name, &has);
    if (!has) continue;
    char* end = nullptr;
    switch (a.type) {
      case ArgType::Number:
      case ArgType::Integer: {
        const double d = std::strtod(v.c_str(), &end);
        if (v.empty() || *end != '\0' || !std::isfinite(d) || (a.type == ArgType::Integer && d != std::floor(d)))
          fail(400, a.name + " must be a number");
        args[a.name] = a.type == ArgType::Integer ? json(static_cast<long long>(d)) : json(d);
        break;
      }
      case ArgType::Bool:
        if (v != "0" && v != "1" && v != "true" && v != "false") fail(400, a.name + " must be 0 or 1");
        args[a.name] = v == "1" || v == "true";
        break;
      default: args[a.name] = v;
    }
  }
  return args;
}

Response pngResponse(const std::vector<uint8_t>& buf) {
  Response r;
  r.content_type = "image/png";
  r.body.assign(buf.begin(), buf.end());
  return r;
}

std::string contentType(const fs::path& p) {
  const std::string e = p.extension().string();
  if (e == ".html") return "text/html; charset=utf-8";
  if (e == ".js" || e == ".mjs") return "text/javascript; charset=utf-8";
  if (e == ".css") return "text/css; charset=utf-8";
  if (e == ".json") return "application/json";
  if (e == ".png") return "image/png";
  if (e == ".svg") return "image/svg+xml";
  if (e == ".ico") return "image/x-icon";
  return "application/octet-stream";
}

} // namespace

Response jsonResponse(int status, const json& j) {
  Response r;
  r.status = status;
  r.body = j.dump(-1, ' ', false, json::error_handler_t::replace);
  return r;
}

Response errorResponse(int status, const std::string& why) { return jsonResponse(status, {{"error", why}}); }

bool isLoopback(const std::string& a) {
  return a == "localhost" || a == "::1" || a == "[::1]" || a.rfind("127.", 0) == 0;
}

Api::Api(ServerOptions opt) : opt_(std::move(opt)), reg_(opt_.max_sessions, opt_.idle_timeout_s) {
  if (opt_.static_dir.empty()) opt_.static_dir = LCNP_WEB_STATIC_DIR;
}

bool Api::authorized(const Request& r) const {
  if (opt_.token.empty()) return true;
  const std::string bearer = "Bearer ";  // the one form web/server.cpp passes on (the gate checked the rest)
  return r.authorization.rfind(bearer, 0) == 0 && constantTimeEquals(r.authorization.substr(bearer.size()), opt_.token);
}

const char* answerName(Answer a) {
  switch (a) {
    case Answer::Json: return "json";
    case Answer::Queued: return "queued";
    case Answer::Image: return "png";
    case Answer::JsonLines: return "jsonl";
    case Answer::Server: return "server";
  }
  return "?";
}

// The API: the server's own routes, then one row per Session command a client reaches by a path.
const std::vector<Route>& Api::routes() {
  static const std::vector<Route> table = {
      {"GET", "/api/health", "", Answer::Server, "the server's state and the World backends it knows", &Api::health},
      {"GET", "/api/scenes", "", Answer::Server, "the library's pushing scenes and car scenes", &Api::scenes},
      {"GET", "/api/commands", "", Answer::Server, "the Session's command table and these routes", &Api::commands},
      {"GET", "/api/sessions", "", Answer::Server, "every live session's summary", &Api::listSessions},
      {"POST", "/api/sessions", "", Answer::Server, "creates a session from a scene (201)", &Api::createSession},
      {"GET", "/api/sessions/{id}", "", Answer::Server, "one session's summary", &Api::sessionInfo},
      {"DELETE", "/api/sessions/{id}", "", Answer::Server, "deletes a session (cancels its work)", &Api::deleteSession},
      {"POST", "/api/sessions/{id}/command", "", Answer::Server,
       "any Session command {\"cmd\", …}; \"async\": true queues it", &Api::command},
      {"POST", "/api/sessions/{id}/build_cspace", "build_cspace", Answer::Json, ""},
      {"POST", "/api/sessions/{id}/plan", "plan", Answer::Json, ""},
      {"POST", "/api/sessions/{id}/step", "step", Answer::Json, ""},
      {"POST", "/api/sessions/{id}/run", "run", Answer::Queued, ""},
      {"POST", "/api/sessions/{id}/pause", "pause", Answer::Json, ""},
      {"POST", "/api/sessions/{id}/cancel", "cancel", Answer::Json, ""},
      {"POST", "/api/sessions/{id}/reset", "reset", Answer::Json, ""},
      {"POST", "/api/sessions/{id}/car_run", "car_run", Answer::Queued, ""},
      {"POST", "/api/sessions/{id}/undo", "undo", Answer::Json, ""},
      {"POST", "/api/sessions/{id}/redo", "redo", Answer::Json, ""},
      {"GET", "/api/sessions/{id}/state", "", Answer::Server,
       "the latest snapshot with the backend status (the snapshot command; ?scene=1 adds the scene documents)",
       &Api::state},
      {"GET", "/api/sessions/{id}/scene", "drawing", Answer::Json, ""},
      {"GET", "/api/sessions/{id}/slice", "slice", Answer::Image, ""},
      {"GET", "/api/sessions/{id}/next_segment", "next_segment", Answer::Json, ""},
      {"GET", "/api/sessions/{id}/context", "context", Answer::Json, ""},
      {"GET", "/api/sessions/{id}/facets", "facets", Answer::Json, ""},
      {"GET", "/api/sessions/{id}/log", "run_log", Answer::JsonLines, ""},
      {"GET", "/api/sessions/{id}/backend", "backends", Answer::Json, ""},
      {"POST", "/api/sessions/{id}/backend", "set_backend", Answer::Json, ""},
      {"POST", "/api/sessions/{id}/estop", "estop", Answer::Json, ""},
      {"GET", "/api/sessions/{id}/arm_preview", "arm_preview", Answer::Json, ""},
      {"GET", "/api/sessions/{id}/camera", "camera", Answer::Json, ""},
      {"GET", "/api/sessions/{id}/camera.png", "camera_png", Answer::Image, ""},
      {"GET", "/api/sessions/{id}/ws", "", Answer::Server, "the session's WebSocket (an Upgrade request)",
       &Api::webSocketOnly},
  };
  return table;
}

namespace {
std::string routeHelp(const Route& rt) {
  if (*rt.help || !*rt.command) return rt.help;
  const CommandSpec* c = findCommand(rt.command);
  return c ? c->help : "";
}

// The route's path pattern matches the request's path; {id} takes one segment.
bool matches(const std::vector<std::string>& pattern, const std::vector<std::string>& parts, std::string& id) {
  if (pattern.size() != parts.size()) return false;
  for (size_t i = 0; i < parts.size(); ++i) {
    if (pattern[i] == "{id}") id = parts[i];
    else if (pattern[i] != parts[i]) return false;
  }
  return true;
}
} // namespace

json routesJson() {
  json out = json::array();
  for (const Route& rt : Api::routes())
    out.push_back({{"method", rt.method}, {"path", rt.path}, {"command", rt.command}, {"answer", answerName(rt.answer)},
                   {"help", routeHelp(rt)}});
  return out;
}

std::string routesMarkdown() {
  std::string md = "| method | path | command | arguments | answer | what |\n|---|---|---|---|---|---|\n";
  for (const Route& rt : Api::routes()) {
    std::string cmd, args;
    if (const CommandSpec* c = *rt.command ? findCommand(rt.command) : nullptr) {
      cmd = "`" + c->name + "`";
      for (const ArgSpec& a : c->args) args += (args.empty() ? "" : ", ") + (a.required ? a.name : "[" + a.name + "]");
    }
    md += "| " + std::string(rt.method) + " | `" + rt.path + "` | " + cmd + " | " + args + " | " + answerName(rt.answer) +
          " | " + routeHelp(rt) + " |\n";
  }
  return md;
}

Response Api::handle(const Request& r) {
  try {
    return route(r);
  } catch (const HttpError& e) {
    Response resp = errorResponse(e.status, e.why);
    if (e.status == 405) resp.headers["Allow"] = allowedFor(e.why);
    return resp;
  } catch (const InputError& e) {
    // The one place the Session's typed errors become statuses: the other domain's command, long
    // work going, data not there yet → 409; other bad input → 400. Each names where: the file (a
    // posted scene is "<posted scene>"), the JSON pointer, the reason.
    const bool conflict = dynamic_cast<const DomainError*>(&e) || dynamic_cast<const BusyError*>(&e) ||
                          dynamic_cast<const NotReadyError*>(&e);
    return jsonResponse(conflict ? 409 : 400,
                        {{"error", e.what()}, {"file", e.file}, {"json_path", e.json_path}, {"reason", e.reason}});
  } catch (const json::exception& e) {
    return errorResponse(400, std::string("bad JSON value: ") + e.what());
  } catch (const std::exception& e) {
    return errorResponse(500, std::string("internal error: ") + e.what());
  } catch (...) {
    return errorResponse(500, "internal error");
  }
}

Response Api::route(const Request& r) {
  if (r.path == "/api" || r.path.rfind("/api/", 0) == 0) {
    // The API needs the token; the static client files carry no data and load without it.
    if (!authorized(r)) {
      Response resp = errorResponse(401, "missing or wrong token: send 'Authorization: Bearer <token>' or ?token=<token>");
      resp.headers["WWW-Authenticate"] = "Bearer";
      return resp;
    }
    if (r.body_too_large) fail(413, "request body larger than " + std::to_string(opt_.max_body) + " bytes");
    return api(r);
  }
  if (r.body_too_large) fail(413, "request body larger than " + std::to_string(opt_.max_body) + " bytes");
  return staticFile(r);
}

// Looks the path up in the table: unknown path → 404, unknown session → 404, other method → 405.
Response Api::api(const Request& r) {
  const auto parts = splitPath(r.path);
  std::string id, allowed;
  const Route* hit = nullptr;
  for (const Route& rt : routes()) {
    std::string rid;
    if (!matches(splitPath(rt.path), parts, rid)) continue;
    id = rid;
    allowed += (allowed.empty() ? "" : ", ") + std::string(rt.method);
    if (r.method == rt.method) hit = &rt;
  }
  if (allowed.empty()) fail(404, "no route " + r.path + " (GET /api/commands lists them)");
  std::shared_ptr<SessionEntry> e;
  if (!id.empty() && !(e = reg_.get(id))) fail(404, "unknown session '" + id + "'");
  if (!hit) throw HttpError{405, "method " + r.method + " not allowed here (allowed: " + allowed + ")"};
  if (hit->answer == Answer::Server) return (this->*hit->serve)(r, id);
  return runCommand(*hit, r, *e->session, id);
}

// A client's step may ask for at most max_steps_per_request cycles (the schema's own bound is wider).
void Api::limitSteps(const json& c) const {
  if (c.value("cmd", json()) != "step" || !c.contains("n") || !c["n"].is_number()) return;
  const double n = c["n"].get<double>();
  if (n > opt_.max_steps_per_request)
    fail(400, "\"n\" must be in [1, " + std::to_string(opt_.max_steps_per_request) + "]");
}

Response Api::runCommand(const Route& rt, const Request& r, Session& s, const std::string& id) {
  const CommandSpec& spec = commandOf({{"cmd", rt.command}});
  json args = r.method == "GET" ? queryArgs(r.query, spec) : parseBody(r);
  args["cmd"] = rt.command;
  limitSteps(args);
  if (rt.answer == Answer::Queued) return jsonResponse(202, s.submit(args));
  const json result = s.execute(args);
  if (rt.answer == Answer::JsonLines) {
    Response resp;
    resp.content_type = "application/x-ndjson";
    resp.body = result.value("jsonl", std::string());
    resp.headers["Content-Disposition"] = "attachment; filename=\"run-" + id + ".jsonl\"";
    resp.headers["Cache-Control"] = "no-store";
    return resp;
  }
  if (rt.answer == Answer::Image && result.contains("png") && result["png"].is_binary()) {
    Response resp = pngResponse(result["png"].get_binary());
    resp.headers["Cache-Control"] = "no-store";
    return resp;
  }
  return jsonResponse(200, result);
}

Response Api::health(const Request&, const std::string&) {
  return jsonResponse(200, {{"ok", true}, {"sessions", reg_.size()}, {"max_sessions", reg_.capacity()},
                            {"backends", Session::backends()}});
}

Response Api::scenes(const Request&, const std::string&) {
  // "scenes": the pushing environments (as always); "car_scenes": the car-parking scenes (docs/car.md)
  // "point_scenes": the point robot of chapter 1 (§1.2)
  return jsonResponse(200, {{"scenes", listEnvironments()}, {"car_scenes", libraryCarScenes()}, {"point_scenes", pointScenes()}});
}

Response Api::commands(const Request&, const std::string&) {
  return jsonResponse(200, {{"commands", commandSpecsJson()}, {"routes", routesJson()}});
}

Response Api::listSessions(const Request&, const std::string&) {
  reg_.expire();
  json list = json::array();
  for (auto& e : reg_.list()) list.push_back(sessionSummary(*e));
  return jsonResponse(200, {{"sessions", list}});
}

Response Api::sessionInfo(const Request&, const std::string& id) {
  auto e = reg_.get(id);
  if (!e) fail(404, "unknown session '" + id + "'");
  return jsonResponse(200, sessionSummary(*e));
}

Response Api::deleteSession(const Request&, const std::string& id) {
  reg_.remove(id);
  return jsonResponse(200, {{"ok", true}, {"deleted", id}});
}

Response Api::command(const Request& r, const std::string& id) {
  auto e = reg_.get(id);
  if (!e) fail(404, "unknown session '" + id + "'");
  const json c = remoteCommand(parseBody(r));
  limitSteps(c);
  Session& s = *e->session;
  return jsonResponse(200, c.value("async", false) ? s.submit(c) : s.execute(c));
}

// The snapshot command's answer; without the scene it is serialised once per version (web/sessions.h),
// so many clients polling one run cost one serialisation per snapshot.
Response Api::state(const Request& r, const std::string& id) {
  auto e = reg_.get(id);
  if (!e) fail(404, "unknown session '" + id + "'");
  const json args = queryArgs(r.query, *findCommand("snapshot"));
  if (args.value("scene", false)) return jsonResponse(200, e->session->execute({{"cmd", "snapshot"}, {"scene", true}}));
  Response resp;
  resp.body = e->stateBody();
  return resp;
}

Response Api::webSocketOnly(const Request&, const std::string&) {
  fail(400, "this route is a WebSocket: connect with an Upgrade: websocket request");
}

Response Api::createSession(const Request& r, const std::string&) {
  const json body = parseBody(r);
  const bool inline_scene = body.contains("scene"), named = body.contains("scene_id");
  if (inline_scene == named) fail(400, "give exactly one of \"scene\" (a scene object) or \"scene_id\" (a library name)");
  if (reg_.expire(), reg_.size() >= reg_.capacity())
    fail(429, "too many live sessions (" + std::to_string(reg_.capacity()) + "); delete one first");
  auto s = std::make_unique<Session>();
  if (body.contains("params")) {
    if (!body["params"].is_object()) fail(400, "\"params\" must be an object {name: value}");
  }
  if (inline_scene) {
    if (!body["scene"].is_object())
      fail(400, "\"scene\" must be a scene object (docs/scene-format.md, or a car scene: docs/car.md)");
    // a car scene says so by its format; anything else is read as a pushing scene
    if (isCarSceneJson(body["scene"])) s->setCarScene(parseCarScene(body["scene"], "<posted car scene>"));
    else s->setScene(parseScene(body["scene"], "<posted scene>"));
  } else {
    if (!body["scene_id"].is_string()) fail(400, "\"scene_id\" must be a string");
    const std::string name = body["scene_id"].get<std::string>();
    if (isLibraryScene(name)) s->loadScene(name);
    else if (isLibraryCarScene(name)) s->loadCarScene(carLibraryPath(name));
    else if (const auto points = pointScenes(); std::find(points.begin(), points.end(), name) != points.end())
      s->loadPointScene(name);
    else fail(404, "unknown scene_id '" + name + "' (" + availableScenes() + ")");
  }
  if (body.contains("params")) s->setParams(body["params"]);
  if (body.contains("task")) {
    if (!body["task"].is_string()) fail(400, "\"task\" must be a string");
    if (s->snapshot()->domain == SessionDomain::Car) fail(400, "\"task\": a car scene has no tasks (its start and goal are the scene's)");
    s->selectTask(body["task"].get<std::string>());
  }
  auto snap = s->snapshot();
  const std::string id = reg_.add(std::move(s));
  if (id.empty()) fail(429, "too many live sessions (" + std::to_string(reg_.capacity()) + "); delete one first");
  const std::string name = snap->scene       ? snap->scene->name
                           : snap->car_scene ? snap->car_scene->name
                           : snap->point_scene ? "point:" + snap->point_scene_name
                                               : "";
  return jsonResponse(201, {{"id", id}, {"domain", domainName(snap->domain)}, {"scene", name}, {"task", snap->task_id}});
}

Response Api::staticFile(const Request& r) {
  requireMethod(r, {"GET", "HEAD"});
  std::string rel = r.path;
  if (rel.empty() || rel.back() == '/') rel += "index.html";
  // Refuse any '..' segment, backslash or NUL outright, then check the resolved file is under the root.
  for (const std::string& seg : splitPath(rel))
    if (seg == ".." || seg == ".") fail(403, "path traversal refused");
  if (rel.find('\\') != std::string::npos || rel.find('\0') != std::string::npos) fail(403, "path traversal refused");
  std::error_code ec;
  const fs::path root = fs::weakly_canonical(fs::path(opt_.static_dir), ec);
  const fs::path file = fs::weakly_canonical(root / fs::path(rel.substr(1)), ec);
  if (ec) fail(404, "no file " + r.path);
  const std::string rs = root.string(), fsn = file.string();
  if (fsn.size() <= rs.size() || fsn.compare(0, rs.size(), rs) != 0 || fsn[rs.size()] != '/')
    fail(403, "path traversal refused");
  if (!fs::is_regular_file(file, ec)) fail(404, "no file " + r.path);
  std::ifstream in(file, std::ios::binary);
  if (!in) fail(404, "no file " + r.path);
  std::ostringstream ss;
  ss << in.rdbuf();
  Response resp;
  resp.content_type = contentType(file);
  resp.body = r.method == "HEAD" ? "" : ss.str();
  resp.headers["Cache-Control"] = "no-cache";
  return resp;
}

std::string urlDecode(const std::string& s, bool plus_is_space) {
  std::string out;
  out.reserve(s.size());
  auto hex = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size() && hex(s[i + 1]) >= 0 && hex(s[i + 2]) >= 0) {
      out += char(hex(s[i + 1]) * 16 + hex(s[i + 2]));
      i += 2;
    } else if (s[i] == '+' && plus_is_space) {
      out += ' ';
    } else {
      out += s[i];
    }
  }
  return out;
}

std::string queryParam(const std::string& query, const std::string& name, bool* found) {
  if (found) *found = false;
  size_t pos = 0;
  while (pos <= query.size()) {
    size_t amp = query.find('&', pos);
    if (amp == std::string::npos) amp = query.size();
    const std::string kv = query.substr(pos, amp - pos);
    const size_t eq = kv.find('=');
    if (urlDecode(kv.substr(0, eq), true) == name) {
      if (found) *found = true;
      return eq == std::string::npos ? "" : urlDecode(kv.substr(eq + 1), true);
    }
    pos = amp + 1;
  }
  return "";
}

} // namespace lcnp::web
