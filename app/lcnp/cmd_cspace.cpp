// lcnp cspace: build the 2+1D C-space of a scene's object (§4.2.4) and report, dump or draw it.
#include "app/lcnp/cli.h"
#include "core/cspace/cspace.h"
#include "core/render/slice_png.h"
#include "core/scene/scene_io.h"
#include "core/util/error.h"

#include <chrono>
#include <cstdio>
#include <iostream>

using namespace lcnp;
using nlohmann::json;

namespace {



json loopJson(const Loop& l) {
  json a = json::array();
  for (Vec2 p : l) a.push_back({p.x, p.y});
  return a;
}
json polyJson(const Polygon& p) {
  json holes = json::array();
  for (const Loop& h : p.holes) holes.push_back(loopJson(h));
  return {{"outer", loopJson(p.outer)}, {"holes", holes}};
}
json bgrToRgb(cv::Vec3b c) { return {c[2], c[1], c[0]}; }

int run(const cli::Args& a) {
  const std::string path = resolveScenePath(cli::sceneArgument(a));
  Scene scene = loadScene(path);
  for (const std::string& w : scene.warnings) std::cerr << "warning: " << w << "\n";

  // The object: --object, else the first task's, else the first one.
  std::string objectId;
  if (auto o = a.opt("--object")) objectId = *o;
  else if (!scene.tasks.empty()) objectId = scene.tasks.front().object;
  else if (!scene.objects.empty()) objectId = scene.objects.front().id;
  else throw InputError(path, "/objects", "the scene has no object to build a C-space for");
  const Object* object = scene.findObject(objectId);
  if (!object) {
    std::string ids;
    for (const Object& o : scene.objects) ids += (ids.empty() ? "" : ", ") + o.id;
    throw InputError("", "", "--object: no object \"" + objectId + "\" in " + path + " (objects: " + ids + ")");
  }

  GridSpec spec;
  spec.workspace = scene.workspace;
  GridSize gs = scene.grid;
  if (auto g = a.opt("--grid")) {
    auto v = cli::parseGridFlag(*g);
    gs = GridSize{v[0], v[1], v[2]};
  }
  spec.nx = gs.nx;
  spec.ny = gs.ny;
  spec.nt = gs.nt;

  // Slice to draw, checked before the build so bad input fails fast.
  std::optional<std::pair<double, std::string>> png;
  if (a.has("--slice-png")) {
    const std::vector<std::string>& v = a.flags.at("--slice-png");
    if (v.size() != 2) throw InputError("", "", "--slice-png expects DEG FILE");
    try {
      size_t used = 0;
      double d = std::stod(v[0], &used);
      if (used != v[0].size() || !std::isfinite(d)) throw std::invalid_argument(v[0]);
      png.emplace(d, v[1]);
    } catch (const std::exception&) {
      throw InputError("", "", "--slice-png expects an angle in degrees first, got '" + v[0] + "'");
    }
  }

  // Obstacles only: the other movable objects have no place of their own apart from their tasks.
  std::vector<Polygon> obstacles = obstaclePolygons(scene.obstacles);

  auto t0 = std::chrono::steady_clock::now();
  CSpaceBuild b = buildCSpace(object->polygon, obstacles, spec, true);
  double totalMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  const size_t occupied = b.grid.occupiedCount();

  std::vector<std::string> pgms;
  // An unwritable output place is bad input too (exit 2), not an internal error.
  if (auto dir = a.opt("--dump-pgm")) {
    try {
      pgms = writeSlicePgms(b.grid, *dir);
    } catch (const std::runtime_error& e) {
      throw InputError("", "", std::string("--dump-pgm: ") + e.what());
    }
  }

  json pngInfo;
  if (png) {
    int k = spec.sliceOf(degToRad(png->first));
    SliceView view;
    view.grid = &b.grid;
    view.k = k;
    view.obstacles = obstacles;
    view.object = object->polygon;
    view.title = scene.name + ": object " + object->id + (object->shape.empty() ? "" : " (" + object->shape + ")");
    for (const Polygon& o : obstacles) {
      std::vector<Segment> segs = cobstacleBoundary(object->polygon, o, k * spec.dtheta());
      view.boundary.insert(view.boundary.end(), segs.begin(), segs.end());
    }
    try {
      writeSlicePng(view, png->second);
    } catch (const std::runtime_error& e) {
      throw InputError("", "", std::string("--slice-png: ") + e.what());
    }
    SliceLayout L = sliceLayout(spec);
    SliceColours colours;
    pngInfo = {{"file", png->second}, {"k", k}, {"theta_deg", radToDeg(k * spec.dtheta())},
               {"width", L.width}, {"height", L.height}, {"left", L.left}, {"top", L.top}, {"cell_px", L.cell_px},
               {"boundary_segments", view.boundary.size()},
               {"colours", {{"occupied", bgrToRgb(colours.occupied)}, {"free", bgrToRgb(colours.free_cell)},
                            {"boundary", bgrToRgb(colours.boundary)}}}};
  }

  if (a.json()) {
    json obs = json::array();
    for (const Polygon& o : obstacles) obs.push_back(polyJson(o));
    json j{{"scene", scene.name},
           {"file", path},
           {"object_id", object->id},
           {"grid", {spec.nx, spec.ny, spec.nt}},
           {"workspace", {spec.workspace.xmin, spec.workspace.ymin, spec.workspace.xmax, spec.workspace.ymax}},
           {"cells", spec.cellCount()},
           {"occupied", occupied},
           {"build_ms", b.build_ms},
           {"total_ms", totalMs},
           {"facets", b.facets.size()},
           {"missed_facets", b.missed_facets.size()},
           {"mesh_triangles", b.mesh.triangles.size()},
           {"object", polyJson(object->polygon)},
           {"obstacles", obs}};
    if (!pgms.empty()) j["pgm"] = {{"dir", *a.opt("--dump-pgm")}, {"files", pgms.size()}};
    if (png) j["slice_png"] = pngInfo;
    cli::printJson(j);
    return 0;
  }
  std::printf("scene      %s (%s)\n", scene.name.c_str(), path.c_str());
  std::printf("object     %s%s, %zu vertices, %zu holes\n", object->id.c_str(),
              object->shape.empty() ? "" : (" (" + object->shape + ")").c_str(), object->polygon.outer.size(),
              object->polygon.holes.size());
  std::printf("obstacles  %zu\n", obstacles.size());
  std::printf("grid       %d x %d x %d = %zu cells (cell %.2f x %.2f mm, %.1f deg)\n", spec.nx, spec.ny, spec.nt,
              spec.cellCount(), spec.dx() * 1000, spec.dy() * 1000, radToDeg(spec.dtheta()));
  std::printf("occupied   %zu cells (%.1f%%)\n", occupied, 100.0 * occupied / double(spec.cellCount()));
  std::printf("facets     %zu (%zu missed by the slices)\n", b.facets.size(), b.missed_facets.size());
  std::printf("time       %.1f ms occupancy, %.1f ms in all\n", b.build_ms, totalMs);
  if (!pgms.empty()) std::printf("wrote      %zu PGM slices to %s\n", pgms.size(), a.opt("--dump-pgm")->c_str());
  if (png)
    std::printf("wrote      %s (slice %d, theta %.1f deg)\n", png->second.c_str(), pngInfo["k"].get<int>(),
                pngInfo["theta_deg"].get<double>());
  return 0;
}

cli::Register reg({"cspace", "build a scene object's C-space (occupancy grid, facets); dump or draw slices",
                   "usage: lcnp cspace SCENE [--object ID] [--grid NXxNYxNT] [--json] [--slice-png DEG FILE] [--dump-pgm DIR]\n\n"
                   "Builds the 2+1D C-space (x, y, theta) of one movable object among the scene's obstacles\n"
                   "(other movable objects are not obstacles) on the scene's grid.\n"
                   "  SCENE               a scene file, or a library name (e.g. peg-in-hole)\n"
                   "  --object ID         the object (default: the first task's object, else the first object)\n"
                   "  --grid NXxNYxNT     grid size (default: the scene's \"grid\", else 128x128x60)\n"
                   "  --json              print one JSON object: grid, occupied, build_ms, facets, missed_facets,\n"
                   "                      workspace, object (object frame), obstacles (table frame)\n"
                   "  --slice-png DEG FILE  draw the slice nearest DEG degrees to a PNG\n"
                   "  --dump-pgm DIR      write one binary PGM per slice (slice_000.pgm ...; row 0 = highest y,\n"
                   "                      255 = occupied)",
                   {{"--object", 1}, {"--grid", 1}, {"--json", 0}, {"--slice-png", 2}, {"--dump-pgm", 1}},
                   run});

} // namespace
