// simulatePush: the simple entry point. It prepares (and caches) the object's push model, integrates
// the push with the ICR mechanics and, among obstacles, hands every step to the contact response
// (sequential push-back or penalty forces folded into the moment balance).
#include "core/push/push.h"

#include "core/push/collide.h"
#include "core/push/contact_graph.h"
#include "core/push/push_model.h"
#include "core/push/response.h"

#include <memory>

namespace lcnp {

const char* contactModeName(ContactMode m) {
  switch (m) {
    case ContactMode::None: return "none";
    case ContactMode::Stick: return "stick";
    case ContactMode::Slide: return "slide";
    case ContactMode::Mixed: return "mixed";
  }
  return "none";
}

namespace {

bool sameLoop(const Loop& a, const Loop& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (!(a[i] == b[i])) return false;
  return true;
}

bool samePolygon(const Polygon& a, const Polygon& b) {
  if (!sameLoop(a.outer, b.outer) || a.holes.size() != b.holes.size()) return false;
  for (size_t i = 0; i < a.holes.size(); ++i)
    if (!sameLoop(a.holes[i], b.holes[i])) return false;
  return true;
}

bool sameSupport(const SupportModel& a, const SupportModel& b) {
  return a.kind == b.kind && sameLoop(a.points, b.points) && a.weights == b.weights;
}

// The last prepared object and obstacle field per thread: the engine pushes the same object many
// times (forward tables, runs), so the hull, the support forces and the offsets are built once.
struct Cache {
  Polygon object;
  SupportModel support;
  double mu_c = -1, mu_s = -1, radius = -1;
  std::unique_ptr<PushModel> model;
  std::unique_ptr<PreparedObject> prepared;
  std::vector<Obstacle> obstacles;
  std::unique_ptr<ObstacleField> field;
};

bool sameObstacles(const std::vector<Obstacle>& a, const std::vector<Obstacle>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (a[i].id != b[i].id || !samePolygon(a[i].polygon, b[i].polygon)) return false;
  return true;
}

PushModel& cachedModel(Cache& c, const Polygon& object, const PushParams& p, std::mt19937_64& rng) {
  const bool same = c.model && samePolygon(c.object, object) && sameSupport(c.support, p.support) &&
                    c.mu_c == p.mu_contact && c.mu_s == p.mu_support && c.radius == p.pusher_radius;
  if (!same) {
    c.model = std::make_unique<PushModel>(makePushModel(object, p, rng));
    c.prepared.reset();
    c.object = object;
    c.support = p.support;
    c.mu_c = p.mu_contact, c.mu_s = p.mu_support, c.radius = p.pusher_radius;
  } else if (p.support.kind == SupportKind::Random3) {
    setSupport(*c.model, random3Support(object, rng));  // redrawn per push (§4.2.1)
  }
  return *c.model;
}

} // namespace

PushResult simulatePush(const PushEnvironment& env, const Pose2& pose, const PushAction& action,
                        const PushParams& params, std::mt19937_64& rng, bool record_steps) {
  thread_local Cache cache;
  const PushModel& model = cachedModel(cache, env.object, params, rng);
  FreePushOptions opt;
  opt.step = params.step > 0 ? params.step : 0.0005;
  opt.record_steps = record_steps;
  if (env.obstacles.empty()) {
    FreePushResult r = pushFree(model, pose, action, opt);
    r.result.start_inside = r.start_inside;
    r.result.corner_turns = r.corner_turns;
    r.result.stalled = r.stalled;
    return r.result;
  }
  if (!cache.prepared) cache.prepared = std::make_unique<PreparedObject>(prepareObject(env.object));
  if (!cache.field || !sameObstacles(cache.obstacles, env.obstacles)) {
    cache.field = std::make_unique<ObstacleField>(prepareObstacles(env.obstacles));
    cache.obstacles = env.obstacles;
  }
  const PreparedObject& obj = *cache.prepared;
  const ObstacleField& field = *cache.field;
  ContactGraph graph;
  ResponseOptions ropt;
  graph.update(obj, pose, field, ropt.contact_tol);
  const bool penalty = params.response == ContactResponse::Penalty;
  const double weight = params.weight > 0 ? params.weight : 1.0;
  if (penalty) {
    // Penalty contact forces (table frame, N) join the support friction (units of m·g) in the ICR
    // moment balance as an external wrench in the object frame.
    opt.external_at = [&](const Pose2& p) {
      Wrench w;
      for (const PointForce& f : penaltyForces(graph)) {
        const Vec2 q = inverseTransformPoint(p, f.point);
        const Vec2 F = (1.0 / weight) * rotate(f.force, -p.theta);
        w.force += F;
        w.moment += cross(q, F);
      }
      return w;
    };
  }
  opt.hook = [&](const Pose2& from, Pose2& to, const PusherMotion& pm) {
    if (penalty) updatePenaltyForces(graph, screwBetween(from, to), params.penalty);
    // The pusher is a constraint too: the object gives way to it while sliding along an obstacle.
    StepOutcome o = constrainedStep(obj, from, to, field, &graph, PusherStep{pm.from, pm.to, pm.normal}, ropt);
    if (!o.blocked) return false;
    to = o.pose;
    return true;
  };
  FreePushResult r = pushFree(model, pose, action, opt);
  r.result.start_inside = r.start_inside;
  r.result.corner_turns = r.corner_turns;
  r.result.jammed = r.jammed;
  r.result.stalled = r.stalled;
  graph.update(obj, r.result.after, field, ropt.contact_tol);
  r.result.collisions = graph.collisionContacts();
  return r.result;
}

} // namespace lcnp
