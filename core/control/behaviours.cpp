#include "core/control/behaviours.h"

#include "core/control/geometric_rule.h"
#include "core/cspace/grid.h"

#include <algorithm>
#include <cmath>

namespace lcnp {

const char* behaviourName(Behaviour b) {
  switch (b) {
    case Behaviour::SlideAlongContact: return "slide_along_contact";
    case Behaviour::ReturnToPath: return "return_to_path";
    case Behaviour::FollowPath: return "follow_path";
    case Behaviour::None: break;
  }
  return "none";
}

double strayThreshold(double cell_dx, double cell_dy, double sensing_position) {
  return 0.5 * std::hypot(cell_dx, cell_dy) + sensing_position;
}

std::optional<PushAction> translatePush(const Polygon& objectLocal, const Pose2& at, Vec2 dir, double len,
                                        const BehaviourParams& p) {
  if (norm(dir) < 1e-12 || objectLocal.outer.size() < 3) return std::nullopt;
  const Vec2 u = normalized(rotate(dir, -at.theta));  // object frame
  double t = 0;
  if (farthestRayCrossing(objectLocal.outer, -1.0 * u, &t) < 0) return std::nullopt;
  const Vec2 contact = -t * u;  // on the far side, on the line through the centre
  return PushAction{transformPoint(at, contact - p.standoff * u), (p.standoff + std::min(p.d, len)) * rotate(u, at.theta)};
}

std::optional<PushAction> rotatePush(const Polygon& objectLocal, const Pose2& at, int sign, double len,
                                     const BehaviourParams& p) {
  const Loop& l = objectLocal.outer;
  int best = -1;
  double best_moment = 0;
  Vec2 best_mid, best_in;
  for (size_t i = 0; i < l.size(); ++i) {
    const Vec2 a = l[i], b = l[(i + 1) % l.size()];
    if (norm(b - a) < 1e-9) continue;
    const Vec2 in = normalized(Vec2{-(b - a).y, (b - a).x});  // inward for a counter-clockwise loop
    // a fifth of the edge in from either end (off the vertices; the midpoint of a symmetric edge has
    // no moment)
    for (double s : {0.2, 0.8}) {
      const Vec2 q = a + s * (b - a);
      const double moment = sign * cross(q, in);
      if (moment > best_moment) best_moment = moment, best = int(i), best_mid = q, best_in = in;
    }
  }
  if (best < 0) return std::nullopt;
  return PushAction{transformPoint(at, best_mid - p.standoff * best_in),
                    (p.standoff + std::min(p.d, len)) * rotate(best_in, at.theta)};
}

namespace {

// The nearest point of the path's polyline from segment `from` on.
Vec2 nearestOnPath(const std::vector<Pose2>& path, int from, Vec2 q, double* dist) {
  Vec2 best{path.back().x, path.back().y};
  double bd = norm(q - best);
  for (size_t i = size_t(std::max(0, from)); i + 1 < path.size(); ++i) {
    const Vec2 a{path[i].x, path[i].y}, b{path[i + 1].x, path[i + 1].y};
    const Vec2 e = b - a;
    const double ee = dot(e, e);
    const double s = ee > 0 ? std::clamp(dot(q - a, e) / ee, 0.0, 1.0) : 0.0;
    const Vec2 c = a + s * e;
    if (norm(q - c) < bd) bd = norm(q - c), best = c;
  }
  *dist = bd;
  return best;
}

// The wanted translation with its components into the context's walls dropped (Fig. 1-15's rule).
Vec2 alongWalls(uint8_t ctx, Vec2 v) {
  if ((ctx & kPlusX) && v.x > 0) v.x = 0;
  if ((ctx & kMinusX) && v.x < 0) v.x = 0;
  if ((ctx & kPlusY) && v.y > 0) v.y = 0;
  if ((ctx & kMinusY) && v.y < 0) v.y = 0;
  return v;
}

} // namespace

BehaviourChoice chooseBehaviour(const Polygon& objectLocal, const BehaviourInput& in, const BehaviourParams& p) {
  BehaviourChoice c;
  const Vec2 at{in.at.x, in.at.y};
  // ReturnToPath's trigger: strayed beyond the threshold from the rest of the nominal path.
  double off = 0;
  const Vec2 back = in.path.empty() ? Vec2{in.target.x, in.target.y} : nearestOnPath(in.path, in.segment, at, &off);
  const bool strayed = !in.path.empty() && off > in.stray;
  // FollowPath's wanted motion toward the waypoint; it rotates when the turn moves the object's
  // farthest point more than the translation moves the centre.
  const Vec2 to_wp = Vec2{in.target.x, in.target.y} - at;
  const double dtheta = wrapPi(in.target.theta - in.at.theta);
  const double r = maxRadius(objectLocal);
  const bool rotate_wanted = !strayed && norm(to_wp) < std::abs(dtheta) * r;
  // The translation the winner of ReturnToPath / FollowPath would push for.
  const Vec2 want = strayed ? back - at : to_wp;

  // SlideAlongContact: Blocked on a side the wanted translation points into. It inhibits the others.
  if (!rotate_wanted && in.context != 0) {
    const Vec2 slide = alongWalls(in.context, want);
    if (norm(slide) < norm(want) - 1e-12) {
      c.active = Behaviour::SlideAlongContact;
      c.why = "blocked (context " + std::to_string(int(in.context)) + ") against the wanted translation";
      c.push = translatePush(objectLocal, in.at, slide, norm(slide), p);
      if (!c.push) c.why += "; nothing left along the walls";
      return c;
    }
  }
  if (strayed) {
    c.active = Behaviour::ReturnToPath;
    c.why = "strayed " + std::to_string(off) + " m from the nominal path (threshold " + std::to_string(in.stray) + " m)";
    c.push = translatePush(objectLocal, in.at, want, norm(want), p);
    return c;
  }
  c.active = Behaviour::FollowPath;
  if (rotate_wanted) {
    c.why = std::string("rotate ") + (dtheta > 0 ? "counter-clockwise" : "clockwise") + " toward the waypoint";
    c.push = rotatePush(objectLocal, in.at, dtheta > 0 ? 1 : -1, std::abs(dtheta) * r, p);
    if (!c.push) c.why += ": no edge turns it that way";
  } else {
    c.why = "translate toward the waypoint";
    c.push = translatePush(objectLocal, in.at, want, norm(want), p);
    if (!c.push) c.why += ": at the waypoint, nothing to do";
  }
  return c;
}

} // namespace lcnp
