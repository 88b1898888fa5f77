#include "web/api.h"

#include "core/car/car_model.h"
#include "core/car/car_scene.h"
#include "core/exec/runlog.h"
#include "core/render/slice_png.h"
#include "core/scene/json_read.h"
#include "core/scene/scene_io.h"
#include "core/util/error.h"
#include "core/util/files.h"
#include "core/view/view_json.h"

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cerrno>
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

// The library file itself (never a file of that name in the server's working directory).
std::string libraryCarScenePath(const std::string& name) { return assetDir() + "/car/" + name + ".json"; }

std::string availableScenes() {
  return "scenes: " + joinNames(listEnvironments()) + "; car scenes: " + joinNames(libraryCarScenes());
}

bool isCarSceneObject(const json& j) {
  return j.is_object() && j.contains("format") && j["format"].is_string() && j["format"] == "lcnp-car-scene/1";
}

json sessionSummary(const SessionEntry& e) {
  auto snap = e.session->snapshot();
  const double idle = std::chrono::duration<double>(std::chrono::steady_clock::now() - e.last_used).count();
  json name = snap->scene ? json(snap->scene->name) : snap->car_scene ? json(snap->car_scene->name) : json();
  return {{"id", e.id}, {"domain", snap->domain}, {"scene", name}, {"task", snap->task_id},
          {"status", snap->status}, {"version", snap->version}, {"idle_s", idle}};
}

// Routes and commands of one domain only: the other domain's session answers 409 naming the way out.
void requirePushDomain(const Session& s, const std::string& what) {
  auto snap = s.snapshot();
  if (snap->domain != "car") return;
  fail(409, "the session holds a car scene ('" + (snap->car_scene ? snap->car_scene->name : std::string()) + "'): " +
                what + " is for pushing scenes; use POST .../car_run, or load a pushing scene");
}

void requireCarDomain(const Session& s, const std::string& what) {
  if (s.snapshot()->domain == "car") return;
  fail(409, what + " is for car scenes (docs/car.md): create the session with a car scene_id, or "
                   "{\"cmd\": \"load\", \"path\": NAME} one (car scenes: " + joinNames(libraryCarScenes()) + ")");
}

bool pushOnlyCommand(const std::string& cmd) {
  return cmd == "build_cspace" || cmd == "plan" || cmd == "step" || cmd == "run" || cmd == "improve" || cmd == "reset";
}

// Commands that must not queue behind running work (the worker is busy with the run itself).
// The e-stop and the backend status above all: they must reach a running hardware World at once.
bool immediateCommand(const std::string& cmd) {
  return cmd == "pause" || cmd == "cancel" || cmd == "snapshot" || cmd == "estop" || cmd == "backend_status";
}

json runImmediate(Session& s, const json& c) {
  const std::string cmd = c["cmd"].get<std::string>();
  if (cmd == "pause") s.pause();
  else if (cmd == "cancel") s.cancel();
  else if (cmd == "estop") s.emergencyStop();
  else if (cmd == "backend_status") return {{"ok", true}, {"status", s.backendStatus()}};
  else return stateJson(s, c.value("scene", true));
  return {{"ok", true}};
}

// Parses "i,j,k" (integers) into a cell; false when malformed.
bool parseCell(const std::string& v, Cell& c) {
  int* out[3] = {&c.i, &c.j, &c.k};
  size_t pos = 0;
  for (int n = 0; n < 3; ++n) {
    const size_t end = n < 2 ? v.find(',', pos) : v.size();
    if (end == std::string::npos) return false;
    const std::string part = v.substr(pos, end - pos);
    char* e = nullptr;
    errno = 0;
    const long x = std::strtol(part.c_str(), &e, 10);
    if (part.empty() || *e != '\0' || errno == ERANGE || x < -1000000 || x > 1000000) return false;
    *out[n] = int(x);
    pos = end + 1;
  }
  return true;
}

// Runs one Session command for a remote client: only library scenes may be loaded by name (a
// remote client must not make the server read arbitrary files), long work is refused while busy.
bool working(const Session& s);

json executeCommand(Session& s, const json& command) {
  if (!command.is_object() || !command.contains("cmd") || !command["cmd"].is_string())
    fail(400, "a command is an object with a string \"cmd\"");
  json c = command;
  const std::string cmd = c["cmd"].get<std::string>();
  if (immediateCommand(cmd)) return runImmediate(s, c);
  if ((cmd == "load" || cmd == "load_car") && !(c.contains("scene") && c["scene"].is_object())) {
    if (!c.contains("path") || !c["path"].is_string())
      fail(400, cmd + " needs \"scene\" (object) or \"path\" (library name)");
    const std::string name = c["path"].get<std::string>();
    const bool push = cmd == "load" && isLibraryScene(name);
    if (!push && !isLibraryCarScene(name)) fail(404, "unknown library scene '" + name + "' (" + availableScenes() + ")");
    if (!push) c = {{"cmd", "load_car"}, {"path", libraryCarScenePath(name)}, {"async", c.value("async", false)}};
  }
  if (pushOnlyCommand(cmd)) requirePushDomain(s, cmd);
  if (cmd == "car_run") requireCarDomain(s, cmd);
  if (c.value("async", false)) {
    if (cmd == "run") s.postRun();
    else s.post(c);
    return {{"ok", true}, {"queued", true}};
  }
  if (working(s)) fail(409, "the session is busy (" + s.snapshot()->status + "); pause or cancel it first");
  return s.execute(c);
}

// Long work is going on the session's worker (a run, a C-space build, a plan): a synchronous command
// would block this HTTP thread until it ends, so it is refused instead.
bool working(const Session& s) {
  const std::string& st = s.snapshot()->status;
  return st == "running" || st == "building" || st == "planning";
}

bool finished(const std::string& status) { return status == "succeeded" || status == "failed"; }

// GET /scene in the car domain: the scene file and what the client draws, in metres: the workspace
// rectangle, every obstacle as a polygon (walls as their rectangles), the car body in the car frame.
json carSceneDrawing(const CarScene& sc) {
  json obstacles = json::array();
  for (const Obstacle& o : sc.obstacles) {
    json p = polygonToJson(o.polygon);
    p["id"] = o.id;
    obstacles.push_back(p);
  }
  const Box2& w = sc.workspace;
  return {{"domain", "car"},
          {"car_scene", carSceneToJson(sc)},
          {"drawing",
           {{"workspace", {w.xmin, w.ymin, w.xmax, w.ymax}},
            {"obstacles", obstacles},
            {"car", polygonToJson(carPolygon(sc.car))},
            {"min_turn_radius", sc.car.minTurnRadius()}}}};
}

Response pngResponse(const std::vector<uchar>& buf) {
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

json stateJson(const Session& s, bool with_scene) {
  json j = toJson(*s.snapshot(), with_scene);
  j["backend_status"] = s.backendStatus();
  return j;
}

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

Response Api::handle(const Request& r) {
  try {
    return route(r);
  } catch (const HttpError& e) {
    Response resp = errorResponse(e.status, e.why);
    if (e.status == 405) resp.headers["Allow"] = allowedFor(e.why);
    return resp;
  } catch (const InputError& e) {
    // bad input names where: the file (a posted scene is "<posted scene>"), the JSON pointer, the reason
    return jsonResponse(400, {{"error", e.what()}, {"file", e.file}, {"json_path", e.json_path}, {"reason", e.reason}});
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
    return api(r, r.path.size() > 4 ? r.path.substr(5) : "");
  }
  if (r.body_too_large) fail(413, "request body larger than " + std::to_string(opt_.max_body) + " bytes");
  return staticFile(r);
}

Response Api::api(const Request& r, const std::string& rest) {
  const auto parts = splitPath(rest);
  if (parts.empty()) fail(404, "no route /api/ (see /api/health)");
  if (parts[0] == "health" && parts.size() == 1) {
    requireMethod(r, {"GET"});
    return jsonResponse(200, {{"ok", true}, {"sessions", reg_.size()}, {"max_sessions", reg_.capacity()},
                              {"backends", Session::backends()}});
  }
  if (parts[0] == "scenes" && parts.size() == 1) {
    requireMethod(r, {"GET"});
    // "scenes": the pushing environments (as always); "car_scenes": the car-parking scenes (docs/car.md)
    return jsonResponse(200, {{"scenes", listEnvironments()}, {"car_scenes", libraryCarScenes()}});
  }
  if (parts[0] == "sessions") {
    if (parts.size() == 1) {
      requireMethod(r, {"GET", "POST"});
      if (r.method == "POST") return createSession(r);
      reg_.expire();
      json list = json::array();
      for (auto& e : reg_.list()) list.push_back(sessionSummary(*e));
      return jsonResponse(200, {{"sessions", list}});
    }
    if (parts.size() <= 3) return sessionRoute(r, parts[1], parts.size() == 3 ? parts[2] : "");
  }
  fail(404, "no route " + r.path);
}

Response Api::createSession(const Request& r) {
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
    if (isCarSceneObject(body["scene"])) s->setCarScene(parseCarScene(body["scene"], "<posted car scene>"));
    else s->setScene(parseScene(body["scene"], "<posted scene>"));
  } else {
    if (!body["scene_id"].is_string()) fail(400, "\"scene_id\" must be a string");
    const std::string name = body["scene_id"].get<std::string>();
    if (isLibraryScene(name)) s->loadScene(name);
    else if (isLibraryCarScene(name)) s->loadCarScene(libraryCarScenePath(name));
    else fail(404, "unknown scene_id '" + name + "' (" + availableScenes() + ")");
  }
  if (body.contains("params")) s->setParams(body["params"]);
  if (body.contains("task")) {
    if (!body["task"].is_string()) fail(400, "\"task\" must be a string");
    if (s->snapshot()->domain == "car") fail(400, "\"task\": a car scene has no tasks (its start and goal are the scene's)");
    s->selectTask(body["task"].get<std::string>());
  }
  auto snap = s->snapshot();
  const std::string id = reg_.add(std::move(s));
  if (id.empty()) fail(429, "too many live sessions (" + std::to_string(reg_.capacity()) + "); delete one first");
  const std::string name = snap->scene ? snap->scene->name : snap->car_scene ? snap->car_scene->name : "";
  return jsonResponse(201, {{"id", id}, {"domain", snap->domain}, {"scene", name}, {"task", snap->task_id}});
}

Response Api::sessionRoute(const Request& r, const std::string& id, const std::string& sub) {
  auto e = reg_.get(id);
  if (!e) fail(404, "unknown session '" + id + "'");
  Session& s = *e->session;
  if (sub.empty()) {
    requireMethod(r, {"GET", "DELETE"});
    if (r.method == "DELETE") {
      reg_.remove(id);
      return jsonResponse(200, {{"ok", true}, {"deleted", id}});
    }
    return jsonResponse(200, sessionSummary(*e));
  }
  if (sub == "command") {
    requireMethod(r, {"POST"});
    return jsonResponse(200, executeCommand(s, parseBody(r)));
  }
  if (sub == "plan" || sub == "reset" || sub == "build_cspace" || sub == "pause" || sub == "cancel") {
    requireMethod(r, {"POST"});
    parseBody(r);  // rejects a malformed body even where none is needed
    return jsonResponse(200, executeCommand(s, {{"cmd", sub}}));
  }
  if (sub == "step") {
    requireMethod(r, {"POST"});
    const json body = parseBody(r);
    long n = 1;
    if (body.contains("n")) {
      if (!body["n"].is_number_integer()) fail(400, "\"n\" must be an integer");
      n = body["n"].get<long>();
      if (n < 1 || n > opt_.max_steps_per_request)
        fail(400, "\"n\" must be in [1, " + std::to_string(opt_.max_steps_per_request) + "]");
    }
    json records = json::array();
    long done = 0;
    for (; done < n; ++done) {
      if (done > 0 && finished(s.snapshot()->status)) break;
      json res = executeCommand(s, {{"cmd", "step"}});
      records.push_back(res["record"]);
    }
    auto snap = s.snapshot();
    return jsonResponse(200, {{"ok", true}, {"steps", done}, {"status", snap->status}, {"records", records}});
  }
  if (sub == "run") {
    // Asynchronous: the run goes on the session's worker; follow it in /state or the WebSocket.
    requireMethod(r, {"POST"});
    parseBody(r);
    requirePushDomain(s, "run");
    if (working(s)) fail(409, "the session is busy (" + s.snapshot()->status + ")");
    s.postRun();
    return jsonResponse(202, {{"ok", true}, {"queued", true}});
  }
  if (sub == "car_run") {
    // Asynchronous like /run: the car scene is planned and tracked on the session's worker (§4.3);
    // the figures and the poses arrive in /state's "car_run" (and on the WebSocket).
    requireMethod(r, {"POST"});
    const json body = parseBody(r);
    for (auto it = body.begin(); it != body.end(); ++it)
      if (it.key() != "params") fail(400, "unknown key \"" + it.key() + "\" (car_run takes an optional \"params\")");
    if (body.contains("params") && !body["params"].is_object()) fail(400, "\"params\" must be an object {name: value}");
    requireCarDomain(s, "car_run");
    if (working(s)) fail(409, "the session is busy (" + s.snapshot()->status + ")");
    if (body.contains("params")) s.setParams(body["params"]);  // all or none; bad ones are a 400
    s.postRunCar();
    return jsonResponse(202, {{"ok", true}, {"queued", true}});
  }
  if (sub == "state") {
    requireMethod(r, {"GET"});
    bool found = false;
    const std::string sc = queryParam(r.query, "scene", &found);
    if (found && (sc == "1" || sc == "true")) return jsonResponse(200, stateJson(s, true));
    Response resp;
    resp.body = e->stateBody();  // serialised once per version (web/sessions.h)
    return resp;
  }
  if (sub == "scene") {
    requireMethod(r, {"GET"});
    auto snap = s.snapshot();
    if (snap->domain == "car" && snap->car_scene) return jsonResponse(200, carSceneDrawing(*snap->car_scene));
    if (!snap->scene) fail(409, "the session has no scene");
    SceneViewOptions vo;
    for (size_t t = 0; t < snap->scene->tasks.size(); ++t)
      if (snap->scene->tasks[t].id == snap->task_id) vo.task = int(t);
    if (snap->has_run && snap->true_pose) vo.current = *snap->true_pose;
    json j = {{"scene", sceneToJson(*snap->scene)}, {"task_id", snap->task_id}, {"drawing", toJson(drawScene(*snap->scene, vo))},
              {"palette", paletteJson()}};
    j["path"] = snap->path ? toJson(drawPath(snap->path->waypoints)) : json::array();
    return jsonResponse(200, j);
  }
  if (sub == "slice") {
    requireMethod(r, {"GET"});
    bool has_theta = false, has_format = false;
    const std::string ts = queryParam(r.query, "theta_deg", &has_theta);
    std::string format = queryParam(r.query, "format", &has_format);
    if (!has_format) format = "png";
    if (format != "png" && format != "json") fail(400, "format must be png or json");
    requirePushDomain(s, "the C-space slice");
    double theta_deg = 0;
    if (has_theta) {
      char* end = nullptr;
      theta_deg = std::strtod(ts.c_str(), &end);
      if (ts.empty() || *end != '\0' || !std::isfinite(theta_deg)) fail(400, "theta_deg must be a number (degrees)");
    }
    auto snap = s.snapshot();
    if (!snap->occupancy || !snap->scene)
      fail(409, "no C-space yet: POST /api/sessions/" + id + "/build_cspace (or /plan) first");
    const OccupancyGrid& g = *snap->occupancy;
    const int k = g.spec.sliceOf(degToRad(theta_deg));
    std::vector<Polygon> obstacles;
    for (const Obstacle& o : snap->scene->obstacles) obstacles.push_back(o.polygon);
    SliceDrawing d = drawSlice(g, k, snap->object, obstacles);
    if (format == "json") {
      json j = toJson(d);
      if (snap->has_run) j["context"] = toJson(contextHighlight(g, snap->cell));
      return jsonResponse(200, j);
    }
    SliceView v;
    v.grid = &g;
    v.k = k;
    v.obstacles = obstacles;
    v.boundary = d.boundary;
    v.object = snap->object;
    v.title = snap->scene->name + ": object " + snap->task.object;
    std::vector<uchar> buf;
    if (!cv::imencode(".png", renderSlice(v), buf)) fail(500, "PNG encoding failed");
    return pngResponse(buf);
  }
  if (sub == "next_segment") {
    // The planner interface's query (§5.3.3): for a reported object pose, the segment of the nominal
    // path the pushed object must follow next (from the nearest path cell; exact when on the path).
    requireMethod(r, {"GET"});
    auto number = [&](const char* k, bool required) {
      bool has = false;
      const std::string v = queryParam(r.query, k, &has);
      if (!has && !required) return 0.0;
      char* end = nullptr;
      const double d = std::strtod(v.c_str(), &end);
      if (!has || v.empty() || *end != '\0' || !std::isfinite(d)) fail(400, std::string(k) + " must be a number");
      return d;
    };
    const Pose2 pose{number("x", true), number("y", true), degToRad(number("theta_deg", false))};
    requirePushDomain(s, "next_segment");
    auto snap = s.snapshot();
    if (!snap->path || !snap->path->found || !snap->occupancy) fail(409, "no nominal path yet: POST /plan first");
    const PlannedPath& path = *snap->path;
    const GridSpec& g = snap->occupancy->spec;
    const std::optional<Cell> c = g.cellOf(pose);
    if (!c) fail(400, "the pose is outside the workspace");
    size_t best = 0;
    double best_d = 1e300;
    for (size_t i = 0; i < path.cells.size(); ++i) {
      const Cell& q = path.cells[i];
      int dk = std::abs(q.k - c->k);
      dk = std::min(dk, g.nt - dk);
      const double d = double(q.i - c->i) * (q.i - c->i) + double(q.j - c->j) * (q.j - c->j) + double(dk) * dk;
      if (d < best_d) best_d = d, best = i;
    }
    // Segment s covers path cells [sum of earlier steps, + its steps]; a shared end cell starts the next.
    size_t seg = 0, first = 0;
    while (seg + 1 < path.segments.size() && best >= first + size_t(path.segments[seg].steps)) first += path.segments[seg++].steps;
    auto pj = [](const Pose2& p) { return json{{"x", p.x}, {"y", p.y}, {"theta_deg", radToDeg(p.theta)}}; };
    json j = {{"cell", {c->i, c->j, c->k}}, {"path_cell", best}, {"on_path", best_d == 0},
              {"distance_cells", std::sqrt(best_d)}, {"at_goal", best + 1 == path.cells.size()},
              {"segments", path.segments.size()}};
    if (!path.segments.empty()) {
      const PathSegment& ps = path.segments[seg];
      j["segment"] = seg;
      j["dir"] = ps.dir;
      j["from_cell"] = {ps.from.i, ps.from.j, ps.from.k};
      j["to_cell"] = {ps.to.i, ps.to.j, ps.to.k};
      if (seg + 1 < path.waypoints.size()) {
        j["from"] = pj(path.waypoints[seg]);
        j["to"] = pj(path.waypoints[seg + 1]);
      }
    }
    return jsonResponse(200, j);
  }
  if (sub == "context") {
    // The context highlight of the run's current cell (DESIGN.md neighbour order), with geometry.
    // With ?cell=i,j,k: the same geometry for any cell of the grid (a replayed record's cell).
    requireMethod(r, {"GET"});
    bool has_cell = false;
    const std::string cs = queryParam(r.query, "cell", &has_cell);
    requirePushDomain(s, "the context");
    auto snap = s.snapshot();
    if (has_cell) {
      Cell c;
      if (!parseCell(cs, c)) fail(400, "cell must be three integers i,j,k");
      if (!snap->occupancy) fail(409, "no C-space yet: POST /api/sessions/" + id + "/build_cspace (or /plan) first");
      const GridSpec& g = snap->occupancy->spec;
      if (c.i < 0 || c.j < 0 || c.i >= g.nx || c.j >= g.ny || c.k < 0 || c.k >= g.nt)
        fail(400, "cell outside the grid " + std::to_string(g.nx) + "×" + std::to_string(g.ny) + "×" + std::to_string(g.nt));
      return jsonResponse(200, toJson(contextHighlight(*snap->occupancy, c)));
    }
    if (!snap->occupancy || !snap->has_run) fail(409, "no run yet: the context exists once a step has run");
    return jsonResponse(200, toJson(contextHighlight(*snap->occupancy, snap->cell)));
  }
  if (sub == "log") {
    // The records published so far: never waits, so it works while a run goes (complete once idle).
    requireMethod(r, {"GET"});
    requirePushDomain(s, "the run log");
    Response resp;
    resp.content_type = "application/x-ndjson";
    resp.body = toJsonLines(s.runLogSoFar());
    resp.headers["Content-Disposition"] = "attachment; filename=\"run-" + id + ".jsonl\"";
    resp.headers["Cache-Control"] = "no-store";
    return resp;
  }
  if (sub == "facets") {
    // The facet mesh of the C-space (cspace.h FacetMesh), θ in degrees as everywhere in the API.
    requireMethod(r, {"GET"});
    requirePushDomain(s, "the facet mesh");
    if (working(s)) fail(409, "the session is busy (" + s.snapshot()->status + "); pause or cancel it first");
    if (!s.snapshot()->scene) fail(409, "the session has no scene");
    std::shared_ptr<const FacetMesh> m = s.facets();
    if (!m) fail(409, "no facet mesh for this session");
    json v = json::array(), t = json::array();
    for (const auto& p : m->vertices) v.push_back({p[0], p[1], radToDeg(p[2])});
    for (const auto& tr : m->triangles) t.push_back({tr[0], tr[1], tr[2]});
    auto snap = s.snapshot();
    json ws = json();
    if (snap->scene) {
      const Box2 b = snap->scene->workspace;
      ws = {b.xmin, b.ymin, b.xmax, b.ymax};
    }
    return jsonResponse(200, {{"object", snap->task.object}, {"workspace", ws}, {"vertex_count", m->vertices.size()},
                              {"triangle_count", m->triangles.size()}, {"vertices", v}, {"triangles", t}});
  }
  if (sub == "backend") {
    // GET: the active backend, the ones available and the live World's status; POST chooses one.
    requireMethod(r, {"GET", "POST"});
    if (r.method == "POST") {
      const json body = parseBody(r);
      if (!body.contains("name") || !body["name"].is_string()) fail(400, "\"name\" must be a backend name (string)");
      const json options = body.contains("options") ? body["options"] : json::object();
      if (!options.is_object()) fail(400, "\"options\" must be an object, e.g. {\"address\": \"HOST:PORT\"}");
      if (options.contains("address") && !options["address"].is_string())
        fail(400, "\"options.address\" must be a string HOST:PORT");
      const std::string name = body["name"].get<std::string>();
      const auto names = Session::backends();
      if (std::find(names.begin(), names.end(), name) == names.end())
        fail(400, "unknown backend '" + name + "' (available: " + joinNames(names) + ")");
      if (working(s)) fail(409, "the session is busy (" + s.snapshot()->status + "); pause or cancel it first");
      s.setBackend(name, options);
    }
    return jsonResponse(200, {{"backend", s.snapshot()->backend}, {"backends", Session::backends()},
                              {"status", s.backendStatus()}});
  }
  if (sub == "estop") {
    // Never queued, never refused: stops the live World's motion and pauses the run.
    requireMethod(r, {"POST"});
    const bool live = s.liveWorld() != nullptr;
    s.emergencyStop();
    return jsonResponse(200, {{"ok", true}, {"live", live}, {"status", s.backendStatus()}});
  }
  if (sub == "camera" || sub == "camera.png") {
    // The camera panel: the frame the backend sees (or the synthetic camera under the table) and,
    // for the JSON, what the recognizer finds in it. Reads the latest snapshot: never waits.
    requireMethod(r, {"GET"});
    bool has_detect = false;
    const std::string d = queryParam(r.query, "detect", &has_detect);
    if (has_detect && d != "0" && d != "1" && d != "true" && d != "false") fail(400, "detect must be 0 or 1");
    const bool detect = sub == "camera" && !(has_detect && (d == "0" || d == "false"));
    requirePushDomain(s, "the camera");
    const CameraView v = s.camera(detect);
    if (sub == "camera") return jsonResponse(200, toJson(v));
    if (!v.frame) fail(409, v.message.empty() ? std::string("no camera frame yet") : v.message);
    const std::vector<uint8_t> png = framePng(v);
    if (png.empty()) fail(500, "PNG encoding failed");
    Response resp = pngResponse(png);
    resp.headers["Cache-Control"] = "no-store";
    return resp;
  }
  if (sub == "ws") fail(400, "this route is a WebSocket: connect with an Upgrade: websocket request");
  fail(404, "no route " + r.path);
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
