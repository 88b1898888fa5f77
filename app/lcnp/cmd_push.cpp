// lcnp push: one push of a scene's object by the quasi-static simulator (§4.2.1, §4.2.3).
#include "app/lcnp/cli.h"
#include "core/push/push.h"
#include "core/push/support.h"
#include "core/scene/scene_io.h"
#include "core/util/error.h"
#include "core/util/files.h"

#include <cstdio>
#include <iostream>

using namespace lcnp;
using nlohmann::json;

namespace {

json poseJson(const Pose2& p) { return json::array({p.x, p.y, radToDeg(p.theta)}); }

const Task* taskFor(const Scene& sc, const std::string& object) {
  for (const Task& t : sc.tasks)
    if (t.object == object) return &t;
  return nullptr;
}

int run(const cli::Args& a) {
  const Scene sc = loadScene(resolveScenePath(cli::sceneArgument(a)));
  std::string id = a.str("--object");
  if (id.empty()) {
    if (sc.objects.size() != 1) throw InputError(sc.source_file, "", "the scene has several objects: choose one with --object");
    id = sc.objects[0].id;
  }
  const Object* obj = sc.findObject(id);
  if (!obj) {
    std::string ids;
    for (const Object& o : sc.objects) ids += (ids.empty() ? "" : ", ") + o.id;
    throw InputError(sc.source_file, "", "--object: no object \"" + id + "\" (objects: " + ids + ")");
  }
  if (!a.has("--action")) throw InputError("", "", "--action X Y DX DY is required");
  const auto act = a.nums("--action", 4);
  Pose2 pose;
  if (a.has("--pose")) {
    const auto p = a.nums("--pose", 3);
    pose = {p[0], p[1], degToRad(p[2])};
  } else if (const Task* t = taskFor(sc, id)) {
    pose = t->start;
  } else {
    throw InputError(sc.source_file, "", "object \"" + id + "\" has no task with a start pose: give --pose X Y THETA_DEG");
  }

  PushParams params;
  if (obj->support) params.support = *obj->support;
  if (obj->mu_contact) params.mu_contact = *obj->mu_contact;
  if (auto s = a.opt("--support")) {
    if (*s == "hull") params.support = {};
    else if (*s == "random3") params.support.kind = SupportKind::Random3;
    else params.support = readSupportFile(*s);
  }
  params.mu_contact = a.num("--mu-contact", params.mu_contact);
  params.mu_support = a.num("--mu-support", params.mu_support);
  params.pusher_radius = a.num("--pusher-radius", params.pusher_radius);
  params.step = a.num("--step", params.step);
  if (!(params.mu_contact >= 0)) throw InputError("", "", "--mu-contact must be >= 0");
  if (!(params.mu_support > 0)) throw InputError("", "", "--mu-support must be > 0");
  if (!(params.pusher_radius >= 0)) throw InputError("", "", "--pusher-radius must be >= 0");
  if (!(params.step > 0 && params.step <= 0.01)) throw InputError("", "", "--step must be in (0, 0.01] metres");
  if (auto r = a.opt("--response")) {
    if (*r == "sequential") params.response = ContactResponse::Sequential;
    else if (*r == "penalty") params.response = ContactResponse::Penalty;
    else throw InputError("", "", "--response expects sequential or penalty, got '" + *r + "'");
  }
  const long seed = a.integer("--seed", 1);

  PushEnvironment env;
  env.object = obj->polygon;
  env.obstacles = sc.obstacles;
  env.workspace = sc.workspace;
  // The other objects stand still where their tasks start: static obstacles for this push. One that
  // overlaps the pushed object there belongs to another experiment of the scene and is left out.
  std::vector<std::string> ignored;
  const Polygon placed = transformed(obj->polygon, pose);
  for (const Object& o : sc.objects) {
    if (o.id == id) continue;
    if (const Task* t = taskFor(sc, o.id)) {
      Polygon other = transformed(o.polygon, t->start);
      if (polygonsOverlap(other, placed)) ignored.push_back(o.id);
      else env.obstacles.push_back({o.id, std::move(other), std::nullopt});
    }
  }
  std::mt19937_64 rng(static_cast<uint64_t>(seed));
  const PushAction action{{act[0], act[1]}, {act[2], act[3]}};
  const PushResult r = simulatePush(env, pose, action, params, rng, a.has("--steps"));

  json out;
  out["object"] = id;
  out["action"] = act;
  out["pose_before"] = poseJson(r.before);
  out["pose_after"] = poseJson(r.after);
  out["contact"] = r.contact;
  out["slipped_off"] = r.slipped_off;
  out["mode"] = contactModeName(r.mode);
  out["pusher_travel"] = r.pusher_travel;
  out["jammed"] = r.jammed;
  out["stalled"] = r.stalled;
  out["start_inside"] = r.start_inside;
  out["corner_turns"] = r.corner_turns;
  json cols = json::array();
  for (const CollisionContact& c : r.collisions)
    cols.push_back({{"obstacle", c.obstacle_id}, {"point", {c.point.x, c.point.y}}, {"type", std::string(1, c.type)}});
  out["collisions"] = cols;
  out["ignored_objects"] = ignored;
  if (a.has("--steps")) {
    json st = json::array();
    for (const PushStep& s : r.steps)
      st.push_back({{"pose", poseJson(s.pose)}, {"pusher", {s.pusher.x, s.pusher.y}}, {"mode", contactModeName(s.mode)}});
    out["steps"] = st;
  }
  if (a.json()) {
    cli::printJson(out);
    return 0;
  }
  std::printf("push %s by [%g %g %g %g]\n", id.c_str(), act[0], act[1], act[2], act[3]);
  std::printf("  before  x %.6f  y %.6f  theta %.3f deg\n", r.before.x, r.before.y, radToDeg(r.before.theta));
  std::printf("  after   x %.6f  y %.6f  theta %.3f deg\n", r.after.x, r.after.y, radToDeg(r.after.theta));
  if (r.start_inside) std::printf("  the pusher starts inside the object: nothing was simulated\n");
  std::printf("  contact %s, mode %s, pusher travel in contact %.4f m%s%s\n", r.contact ? "yes" : "no",
              contactModeName(r.mode), r.pusher_travel, r.slipped_off ? ", slipped off" : "",
              r.jammed ? ", jammed against an obstacle" : "");
  for (const CollisionContact& c : r.collisions)
    std::printf("  touching %s at (%.6f, %.6f)\n", c.obstacle_id.c_str(), c.point.x, c.point.y);
  for (const std::string& o : ignored)
    std::printf("  (object %s overlaps this one at its task start and was left out)\n", o.c_str());
  return 0;
}

cli::Register reg({"push",
                   "simulate one push of a scene object (quasi-static pushing, §4.2.1)",
                   "usage: lcnp push SCENE --object ID --action X Y DX DY [--pose X Y THETA_DEG]\n"
                   "         [--support hull|random3|FILE] [--seed S] [--mu-support M] [--mu-contact M]\n"
                   "         [--response sequential|penalty] [--pusher-radius R] [--step S] [--steps] [--json]\n\n"
                   "Pushes the object from its first task's start pose (or --pose) with the pusher tip moving\n"
                   "from (X, Y) by (DX, DY), table frame, metres. Other objects stand as static obstacles.\n"
                   "A support FILE is JSON {\"points\": [[x, y], ...], \"weights\": [...]} in the object frame.\n"
                   "--steps adds the pose after every integration step. Prints pose_before/pose_after\n"
                   "([x, y, theta_deg]), contact, slipped_off, mode, pusher_travel and collisions.",
                   {{"--object", 1}, {"--action", 4}, {"--pose", 3}, {"--support", 1}, {"--seed", 1},
                    {"--mu-support", 1}, {"--mu-contact", 1}, {"--response", 1}, {"--pusher-radius", 1},
                    {"--step", 1}, {"--steps", 0}, {"--json", 0}},
                   run});

} // namespace
