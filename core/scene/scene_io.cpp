// Scene JSON (docs/scene-format.md): parse with typed reads that name the JSON pointer of every
// problem, then semantic checks shared with validateScene (ids, references, workspace).
#include "core/scene/scene_io.h"
#include "core/scene/grid_limits.h"
#include "core/scene/json_read.h"
#include "core/scene/scene_read.h"
#include "core/scene/shape_files.h"
#include "core/util/files.h"

#include <cmath>
#include <filesystem>
#include <set>

namespace lcnp {

using nlohmann::json;
using jsonread::child;
using jsonread::Reader;

namespace {

constexpr int kMaxGridXY = 4096;
constexpr int kMaxGridT = 3600;
constexpr double kWorkspaceSlack = 1e-9;          // metres; vertices exactly on the border are inside

Loop readLoop(const Reader& r, const json& j, const std::string& path) {
  r.array(j, path);
  // The caps before reading a point: a million vertices are refused at once.
  if (j.size() > kMaxPolygonVertices)
    r.fail(path, "a loop has " + std::to_string(j.size()) + " vertices, more than the " +
                     std::to_string(kMaxPolygonVertices) + " accepted");
  r.vertices += j.size();
  if (r.vertices > jsonread::kMaxDocumentVertices)
    r.fail(path, "the polygons hold more than " + std::to_string(jsonread::kMaxDocumentVertices) +
                     " vertices in all (the most accepted)");
  Loop loop;
  for (size_t i = 0; i < j.size(); ++i) loop.push_back(r.point(j[i], child(path, i)));
  // A closed ring (last vertex repeating the first, as GeoJSON writes it) is the same loop.
  if (loop.size() >= 4 && loop.front() == loop.back()) loop.pop_back();
  if (auto p = loopProblem(loop)) r.fail(path, *p);
  return loop;
}

// Hole placement: inside the outer loop, not meeting it nor each other. Loops are already simple.
void checkHoles(const Reader& r, const Polygon& p, const std::string& path) {
  if (p.holes.empty()) return;
  auto issue = polygonIssue(p);
  if (!issue) return;
  if (issue->hole < 0) r.fail(path, issue->reason);
  r.fail(child(child(path, "holes"), size_t(issue->hole)), issue->reason);
}

Polygon readPolygon(const Reader& r, const json& j, const std::string& path) {
  r.object(j, path, {"outer", "holes"}, false);
  Polygon p;
  p.outer = readLoop(r, r.require(j, path, "outer"), child(path, "outer"));
  if (const json* hs = r.optional(j, "holes")) {
    r.array(*hs, child(path, "holes"));
    if (hs->size() > kMaxPolygonHoles)
      r.fail(child(path, "holes"), "a polygon has " + std::to_string(hs->size()) + " holes, more than the " +
                                       std::to_string(kMaxPolygonHoles) + " accepted");
    for (size_t h = 0; h < hs->size(); ++h) p.holes.push_back(readLoop(r, (*hs)[h], child(child(path, "holes"), h)));
  }
  checkHoles(r, p, path);
  normalizeOrientation(p);
  return p;
}

} // namespace

namespace jsonread {

Pose2 readPose(const Reader& r, const json& j, const std::string& path, bool strict) {
  r.object(j, path, {"x", "y", "theta_deg"}, strict);
  Pose2 p;
  p.x = r.number(r.require(j, path, "x"), child(path, "x"));
  p.y = r.number(r.require(j, path, "y"), child(path, "y"));
  p.theta = degToRad(r.number(r.require(j, path, "theta_deg"), child(path, "theta_deg")));
  return p;
}

Obstacle readObstacle(const Reader& r, const json& j, const std::string& path, size_t index, bool strict,
                      double default_thickness) {
  r.object(j, path, {"id", "polygon", "wall"}, strict);
  Obstacle o;
  const json* id = r.optional(j, "id");
  o.id = id ? r.id(*id, child(path, "id")) : "obstacle-" + std::to_string(index);
  const json* poly = r.optional(j, "polygon");
  const json* wall = r.optional(j, "wall");
  if (bool(poly) == bool(wall)) r.fail(path, "an obstacle needs exactly one of \"polygon\" or \"wall\"");
  if (poly) {
    o.polygon = readPolygon(r, *poly, child(path, "polygon"));
  } else {
    const std::string wp = child(path, "wall");
    r.object(*wall, wp, {"from", "to", "thickness"}, strict);
    Wall w;
    w.thickness = default_thickness;
    w.from = r.point(r.require(*wall, wp, "from"), child(wp, "from"));
    w.to = r.point(r.require(*wall, wp, "to"), child(wp, "to"));
    if (const json* t = r.optional(*wall, "thickness")) w.thickness = r.positive(*t, child(wp, "thickness"));
    if (norm(w.to - w.from) <= 1e-9) r.fail(child(wp, "to"), "a wall needs distinct \"from\" and \"to\" points");
    o.wall = w;
    o.polygon.outer = wallRectangle(w.from, w.to, w.thickness);
  }
  return o;
}

} // namespace jsonread

namespace {

SupportModel readSupport(const Reader& r, const json& j, const std::string& path) {
  r.object(j, path, {"kind", "points", "weights"}, false);
  SupportModel s;
  std::string kind = r.string(r.require(j, path, "kind"), child(path, "kind"));
  if (kind == "hull") s.kind = SupportKind::Hull;
  else if (kind == "random3") s.kind = SupportKind::Random3;
  else if (kind == "points") s.kind = SupportKind::Points;
  else r.fail(child(path, "kind"), "unknown support kind \"" + kind + "\" (hull, random3 or points)");
  if (const json* pts = r.optional(j, "points")) {
    r.array(*pts, child(path, "points"));
    for (size_t i = 0; i < pts->size(); ++i) s.points.push_back(r.point((*pts)[i], child(child(path, "points"), i)));
  }
  if (const json* ws = r.optional(j, "weights")) {
    r.array(*ws, child(path, "weights"));
    for (size_t i = 0; i < ws->size(); ++i) s.weights.push_back(r.nonNegative((*ws)[i], child(child(path, "weights"), i)));
  }
  if (s.kind == SupportKind::Points) {
    if (s.points.empty()) r.fail(path, "a \"points\" support needs a non-empty \"points\" list");
    if (s.weights.empty()) s.weights.assign(s.points.size(), 1.0);
    if (s.weights.size() != s.points.size())
      r.fail(child(path, "weights"), "needs one weight per point (" + std::to_string(s.points.size()) + "), got " +
                                         std::to_string(s.weights.size()));
    double sum = 0;
    for (double w : s.weights) sum += w;
    if (!(sum > 0)) r.fail(child(path, "weights"), "the weights must not all be zero");
  }
  return s;
}

Object readObject(const Reader& r, const json& j, const std::string& path) {
  r.object(j, path, {"id", "shape", "polygon", "support", "mu_contact", "height"}, false);
  Object o;
  o.id = r.id(r.require(j, path, "id"), child(path, "id"));
  const json* shape = r.optional(j, "shape");
  const json* poly = r.optional(j, "polygon");
  if (bool(shape) == bool(poly)) r.fail(path, "an object needs exactly one of \"shape\" or \"polygon\"");
  Polygon filePoly;
  if (shape) {
    const std::string sp = child(path, "shape");
    o.shape = r.string(*shape, sp);
    if (!shapeExists(o.shape)) r.fail(sp, unknownShapeReason(o.shape));
    filePoly = readShapeFile(shapeFilePath(o.shape), o.shape).polygon;
  } else {
    filePoly = readPolygon(r, *poly, child(path, "polygon"));
  }
  o.file_offset = areaCentroid(filePoly);
  o.polygon = translated(filePoly, -o.file_offset);
  // The support points are given in the same frame as the polygon: move them with it.
  if (const json* s = r.optional(j, "support")) {
    o.support = readSupport(r, *s, child(path, "support"));
    for (Vec2& p : o.support->points) p = p - o.file_offset;
  }
  if (const json* m = r.optional(j, "mu_contact")) o.mu_contact = r.nonNegative(*m, child(path, "mu_contact"));
  if (const json* h = r.optional(j, "height")) o.height = r.positive(*h, child(path, "height"));
  return o;
}

std::string unknownLabelReason(const std::string& label) {
  std::string list;
  for (const std::string& l : taskLabels()) list += (list.empty() ? "" : ", ") + l;
  return "unknown task label \"" + label + "\" (labels: " + list + ")";
}

Task readTask(const Reader& r, const json& j, const std::string& path) {
  r.object(j, path, {"id", "object", "start", "goal", "tolerance", "label"}, false);
  Task t;
  t.id = r.id(r.require(j, path, "id"), child(path, "id"));
  t.object = r.string(r.require(j, path, "object"), child(path, "object"));
  t.start = readPose(r, r.require(j, path, "start"), child(path, "start"), false);
  t.goal = readPose(r, r.require(j, path, "goal"), child(path, "goal"), false);
  if (const json* tol = r.optional(j, "tolerance")) {
    const std::string tp = child(path, "tolerance");
    r.object(*tol, tp, {"position", "theta_deg"}, false);
    if (const json* p = r.optional(*tol, "position")) t.tolerance.position = r.positive(*p, child(tp, "position"));
    if (const json* a = r.optional(*tol, "theta_deg")) t.tolerance.theta = degToRad(r.positive(*a, child(tp, "theta_deg")));
  }
  if (const json* l = r.optional(j, "label")) {
    t.label = r.string(*l, child(path, "label"));
    if (!isTaskLabel(t.label)) r.fail(child(path, "label"), unknownLabelReason(t.label));
  }
  return t;
}

// Rules that hold for a parsed scene and for one built in memory; paths point into sceneToJson's document.
void checkSemantics(const Scene& s, const std::string& file) {
  Reader r{file};
  const Box2& w = s.workspace;
  for (double v : {w.xmin, w.ymin, w.xmax, w.ymax})
    if (!std::isfinite(v)) r.fail("/workspace", "the workspace bounds must be finite numbers");
  if (!(w.xmax > w.xmin) || !(w.ymax > w.ymin))
    r.fail("/workspace", "needs xmin < xmax and ymin < ymax ([xmin, ymin, xmax, ymax])");
  if (auto why = gridSizeProblem(s.grid.nx, s.grid.ny, s.grid.nt)) r.fail("/grid", *why);

  std::set<std::string> bodies;
  for (size_t i = 0; i < s.obstacles.size(); ++i) {
    const Obstacle& o = s.obstacles[i];
    const std::string p = child("/obstacles", i);
    if (o.id.empty()) r.fail(child(p, "id"), "an id must not be empty");
    if (!bodies.insert(o.id).second) r.fail(child(p, "id"), "duplicate id \"" + o.id + "\"");
    if (o.wall && !(o.wall->thickness > 0)) r.fail(child(child(p, "wall"), "thickness"), "must be positive");
    if (auto prob = polygonProblem(o.polygon)) r.fail(child(p, o.wall ? "wall" : "polygon"), *prob);
  }
  for (size_t i = 0; i < s.objects.size(); ++i) {
    const Object& o = s.objects[i];
    const std::string p = child("/objects", i);
    if (o.id.empty()) r.fail(child(p, "id"), "an id must not be empty");
    if (!bodies.insert(o.id).second)
      r.fail(child(p, "id"), "duplicate id \"" + o.id + "\" (obstacles and objects share one set of ids)");
    if (auto prob = polygonProblem(o.polygon)) r.fail(child(p, o.shape.empty() ? "polygon" : "shape"), *prob);
  }
  std::set<std::string> tasks;
  for (size_t i = 0; i < s.tasks.size(); ++i) {
    const Task& t = s.tasks[i];
    const std::string p = child("/tasks", i);
    if (t.id.empty()) r.fail(child(p, "id"), "an id must not be empty");
    if (!tasks.insert(t.id).second) r.fail(child(p, "id"), "duplicate task id \"" + t.id + "\"");
    if (!t.label.empty() && !isTaskLabel(t.label)) r.fail(child(p, "label"), unknownLabelReason(t.label));
    const Object* o = s.findObject(t.object);
    if (!o) {
      std::string ids;
      for (const Object& ob : s.objects) ids += (ids.empty() ? "" : ", ") + ob.id;
      r.fail(child(p, "object"), "task names unknown object \"" + t.object + "\" (objects: " +
                                     (ids.empty() ? std::string("none") : ids) + ")");
    }
    for (const char* which : {"start", "goal"}) {
      const Pose2& pose = std::string(which) == "start" ? t.start : t.goal;
      if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.theta))
        r.fail(child(p, which), "the pose must be finite");
      if (auto why = outsideWorkspace(o->polygon, pose, w))
        r.fail(child(p, which), "object \"" + o->id + "\" at the " + which + " pose " + *why);
    }
  }
}

double clean(double v, double step) {
  double q = std::round(v / step) * step;
  return std::abs(q - v) <= 1e-3 * step ? q : v;
}
json pointJson(Vec2 p) { return json::array({clean(p.x, 1e-12), clean(p.y, 1e-12)}); }
json loopJson(const Loop& l) {
  json a = json::array();
  for (Vec2 p : l) a.push_back(pointJson(p));
  return a;
}
json poseJson(const Pose2& p) {
  return {{"x", clean(p.x, 1e-12)}, {"y", clean(p.y, 1e-12)}, {"theta_deg", clean(radToDeg(p.theta), 1e-9)}};
}

} // namespace

json polygonToJson(const Polygon& p) {
  json holes = json::array();
  for (const Loop& h : p.holes) holes.push_back(loopJson(h));
  return {{"outer", loopJson(p.outer)}, {"holes", holes}};
}

Polygon polygonFromJson(const json& j, const std::string& file, const std::string& path) {
  return readPolygon(Reader{file}, j, path);
}

std::optional<std::string> outsideWorkspace(const Polygon& objectLocal, const Pose2& pose, const Box2& ws) {
  Polygon placed = transformed(objectLocal, pose);
  for (size_t i = 0; i < placed.outer.size(); ++i) {
    Vec2 v = placed.outer[i];
    if (v.x < ws.xmin - kWorkspaceSlack || v.x > ws.xmax + kWorkspaceSlack || v.y < ws.ymin - kWorkspaceSlack ||
        v.y > ws.ymax + kWorkspaceSlack) {
      char buf[200];
      std::snprintf(buf, sizeof buf,
                    "is outside the workspace [%g, %g, %g, %g]: vertex %zu lands at (%.4f, %.4f)", ws.xmin, ws.ymin,
                    ws.xmax, ws.ymax, i, v.x, v.y);
      return std::string(buf);
    }
  }
  return std::nullopt;
}

std::vector<std::string> collidingObstacles(const Scene& s, const Polygon& objectLocal, const Pose2& pose) {
  Polygon placed = transformed(objectLocal, pose);
  std::vector<std::string> out;
  for (const Obstacle& o : s.obstacles)
    if (polygonsOverlap(placed, o.polygon)) out.push_back(o.id);
  return out;
}

Scene parseScene(const json& j, const std::string& file) {
  Reader r{file};
  Scene s;
  s.source_file = file;
  r.warnings = &s.warnings;
  r.object(j, "", {"format", "name", "description", "workspace", "grid", "obstacles", "objects", "tasks", "errors", "camera"},
           true);
  if (const json* f = r.optional(j, "format")) {
    std::string fmt = r.string(*f, "/format");
    if (fmt != "lcnp-scene/1") r.fail("/format", "unsupported format \"" + fmt + "\" (this reader knows lcnp-scene/1)");
  }
  if (const json* n = r.optional(j, "name")) s.name = r.string(*n, "/name");
  else s.name = std::filesystem::path(file).stem().string();
  if (const json* d = r.optional(j, "description")) s.description = r.string(*d, "/description");
  if (const json* w = r.optional(j, "workspace")) {
    if (!w->is_array() || w->size() != 4)
      r.fail("/workspace", "expected [xmin, ymin, xmax, ymax], got " + jsonread::describe(*w));
    double v[4];
    for (size_t i = 0; i < 4; ++i) v[i] = r.number((*w)[i], child("/workspace", i));
    s.workspace = {v[0], v[1], v[2], v[3]};
    if (!(v[2] > v[0]) || !(v[3] > v[1])) r.fail("/workspace", "needs xmin < xmax and ymin < ymax ([xmin, ymin, xmax, ymax])");
  }
  if (const json* g = r.optional(j, "grid")) {
    if (!g->is_array() || g->size() != 3) r.fail("/grid", "expected [nx, ny, nt], got " + jsonread::describe(*g));
    s.grid.nx = r.positiveInt((*g)[0], "/grid/0", kMaxGridXY);
    s.grid.ny = r.positiveInt((*g)[1], "/grid/1", kMaxGridXY);
    s.grid.nt = r.positiveInt((*g)[2], "/grid/2", kMaxGridT);
  }
  if (const json* os = r.optional(j, "obstacles")) {
    r.array(*os, "/obstacles");
    for (size_t i = 0; i < os->size(); ++i) s.obstacles.push_back(readObstacle(r, (*os)[i], child("/obstacles", i), i, false, Wall{}.thickness));
  }
  if (const json* os = r.optional(j, "objects")) {
    r.array(*os, "/objects");
    for (size_t i = 0; i < os->size(); ++i) s.objects.push_back(readObject(r, (*os)[i], child("/objects", i)));
  }
  if (const json* ts = r.optional(j, "tasks")) {
    r.array(*ts, "/tasks");
    for (size_t i = 0; i < ts->size(); ++i) s.tasks.push_back(readTask(r, (*ts)[i], child("/tasks", i)));
  }
  if (const json* e = r.optional(j, "errors")) {
    r.object(*e, "/errors", {"push_direction_deg", "position", "theta_deg"}, false);
    if (const json* v = r.optional(*e, "push_direction_deg")) {
      double d = r.nonNegative(*v, "/errors/push_direction_deg");
      if (d >= 90) r.fail("/errors/push_direction_deg", "must be below 90 degrees");
      s.errors.push_direction = degToRad(d);
    }
    if (const json* v = r.optional(*e, "position")) s.errors.position = r.nonNegative(*v, "/errors/position");
    if (const json* v = r.optional(*e, "theta_deg")) {
      double d = r.nonNegative(*v, "/errors/theta_deg");
      if (d > 180) r.fail("/errors/theta_deg", "must be at most 180 degrees");
      s.errors.theta = degToRad(d);
    }
  }
  if (const json* c = r.optional(j, "camera")) {
    if (!c->is_object()) r.fail("/camera", "expected a calibration object, got " + jsonread::describe(*c));
    s.camera_json = c->dump();
  }
  checkSemantics(s, file);
  return s;
}

Scene parseSceneText(const std::string& text, const std::string& file) {
  return parseScene(jsonread::parseText(text, file), file);
}

Scene loadScene(const std::string& path) { return parseSceneText(jsonread::readBounded(path), path); }

void validateScene(const Scene& s) { checkSemantics(s, s.source_file); }

json obstacleToJson(const Obstacle& o) {
  json e{{"id", o.id}};
  if (o.wall)
    e["wall"] = {{"from", pointJson(o.wall->from)}, {"to", pointJson(o.wall->to)}, {"thickness", o.wall->thickness}};
  else
    e["polygon"] = polygonToJson(o.polygon);
  return e;
}

json sceneToJson(const Scene& s) {
  json j;
  j["format"] = "lcnp-scene/1";
  j["name"] = s.name;
  if (!s.description.empty()) j["description"] = s.description;
  j["workspace"] = {s.workspace.xmin, s.workspace.ymin, s.workspace.xmax, s.workspace.ymax};
  j["grid"] = {s.grid.nx, s.grid.ny, s.grid.nt};
  json obstacles = json::array();
  for (const Obstacle& o : s.obstacles) obstacles.push_back(obstacleToJson(o));
  j["obstacles"] = obstacles;
  json objects = json::array();
  for (const Object& o : s.objects) {
    json e{{"id", o.id}};
    if (!o.shape.empty()) e["shape"] = o.shape;
    else e["polygon"] = polygonToJson(translated(o.polygon, o.file_offset));
    if (o.support) {
      static const char* kinds[] = {"hull", "random3", "points"};
      json sj{{"kind", kinds[int(o.support->kind)]}};
      if (!o.support->points.empty()) {
        json pts = json::array();
        for (Vec2 p : o.support->points) pts.push_back(pointJson(p + o.file_offset));
        sj["points"] = pts;
      }
      if (!o.support->weights.empty()) sj["weights"] = o.support->weights;
      e["support"] = sj;
    }
    if (o.mu_contact) e["mu_contact"] = *o.mu_contact;
    e["height"] = o.height;
    objects.push_back(e);
  }
  j["objects"] = objects;
  json tasks = json::array();
  for (const Task& t : s.tasks) {
    json tj = {{"id", t.id}, {"object", t.object}, {"start", poseJson(t.start)}, {"goal", poseJson(t.goal)},
               {"tolerance", {{"position", t.tolerance.position}, {"theta_deg", clean(radToDeg(t.tolerance.theta), 1e-9)}}}};
    if (!t.label.empty()) tj["label"] = t.label;
    tasks.push_back(tj);
  }
  j["tasks"] = tasks;
  j["errors"] = {{"push_direction_deg", clean(radToDeg(s.errors.push_direction), 1e-9)},
                 {"position", s.errors.position},
                 {"theta_deg", clean(radToDeg(s.errors.theta), 1e-9)}};
  if (!s.camera_json.empty()) j["camera"] = jsonread::parseText(s.camera_json, s.source_file);
  return j;
}

void saveScene(const Scene& s, const std::string& path) { writeFileAtomic(path, sceneToJson(s).dump(2) + "\n"); }

} // namespace lcnp
