#include "core/push/collide.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lcnp {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kLenEps = 1e-12;  // metres: below this two positions coincide
constexpr double kDirEps = 1e-9;   // cosine: below this a motion is tangent to an edge

// Is p farther than r from the box of segment ab (a cheap test before segDist2)?
inline bool outsideSegmentBox(Vec2 p, double r, Vec2 a, Vec2 b) {
  return p.x + r < std::min(a.x, b.x) || p.x - r > std::max(a.x, b.x) || p.y + r < std::min(a.y, b.y) ||
         p.y - r > std::max(a.y, b.y);
}

double segDist2(Vec2 p, Vec2 a, Vec2 b) {
  Vec2 ab = b - a;
  double l2 = norm2(ab);
  double s = l2 > 0 ? std::clamp(dot(p - a, ab) / l2, 0.0, 1.0) : 0.0;
  return norm2(p - (a + s * ab));
}

// Outward normal of the edge a→b when the material is on its left.
Vec2 outwardNormal(Vec2 a, Vec2 b) {
  Vec2 e = b - a;
  return normalized(Vec2{e.y, -e.x});
}

void addLoop(LoopSet& ls, const Loop& loop) {
  int base = static_cast<int>(ls.v.size());
  int n = static_cast<int>(loop.size());
  for (int i = 0; i < n; ++i) {
    ls.v.push_back(loop[i]);
    ls.next.push_back(base + (i + 1) % n);
    ls.prev.push_back(base + (i + n - 1) % n);
  }
  for (int i = 0; i < n; ++i) {
    Vec2 p = loop[(i + n - 1) % n], q = loop[i], r = loop[(i + 1) % n];
    ls.convex.push_back(cross(q - p, r - q) > 0 ? 1 : 0);
  }
}

// A point that moves along a screw: its arc (or segment) and a disc that bounds it.
struct Mover {
  Vec2 p0;
  double r = 0;      // arc radius about the centre (rotation)
  Vec2 discCentre;   // bounding disc of the whole path
  double discRadius = 0;
};

// R(dθ) − I of a screw, computed once per query (versine as 2 sin²(dθ/2)).
struct Chord {
  double s = 0, v = 0;
  explicit Chord(const ScrewMotion& m) {
    if (m.translation) return;
    s = std::sin(m.dtheta);
    double h = std::sin(0.5 * m.dtheta);
    v = 2.0 * h * h;
  }
  Vec2 apply(Vec2 r) const { return {-v * r.x - s * r.y, s * r.x - v * r.y}; }
};

Mover makeMover(Vec2 p0, const ScrewMotion& m, const Chord& ch) {
  Mover mv;
  mv.p0 = p0;
  if (m.translation) {
    mv.discCentre = p0 + 0.5 * m.shift;
    mv.discRadius = 0.5 * std::sqrt(norm2(m.shift));
    return mv;
  }
  mv.r = std::sqrt(norm2(p0 - m.centre));
  if (std::fabs(m.dtheta) <= kPi) {
    // An arc of at most π lies within the disc on its chord.
    Vec2 p1 = p0 + ch.apply(p0 - m.centre);
    mv.discCentre = 0.5 * (p0 + p1);
    mv.discRadius = 0.5 * std::sqrt(norm2(p1 - p0));
  } else {
    mv.discCentre = m.centre;
    mv.discRadius = mv.r;
  }
  return mv;
}

// An edge a→b with the outward normal n (entering = crossing to the −n side) and its corners.
struct EdgeRef {
  Vec2 a, b, n;
  Vec2 nPrev, nNext;  // normals of the neighbouring edges at a and at b
  bool convexA = false, convexB = false;
};

// Does a point moving with direction u at a contact point on the edge (at parameter s) enter the
// material? A corner contact at a convex corner enters only if it also crosses the neighbour edge.
bool enters(double un, Vec2 u, double s, double len, const EdgeRef& e, bool curvesIn) {
  bool in = un < -kDirEps || (un <= kDirEps && curvesIn);
  if (!in) return false;
  if (s * len <= kLenEps && e.convexA && dot(u, e.nPrev) >= -kDirEps) return false;
  if ((1.0 - s) * len <= kLenEps && e.convexB && dot(u, e.nNext) >= -kDirEps) return false;
  return true;
}

// Smallest t in [0, tBest) at which the moving point enters across the edge (eq. 4.17 with the
// angle-inclusion test), or kInf. Writes the contact point.
double arcSegment(const Mover& mv, const ScrewMotion& m, const EdgeRef& e, double tBest, Vec2* qOut) {
  Vec2 ab = e.b - e.a;
  double A = norm2(ab);
  if (A <= 0) return kInf;
  double len = std::sqrt(A);
  double sSlack = kLenEps / len;
  if (m.translation) {
    double L = std::sqrt(norm2(m.shift));
    if (L <= kLenEps * 1e-3) return kInf;
    double den = cross(m.shift, ab);
    if (std::fabs(den) <= kDirEps * L * len) return kInf;  // parallel: slides or misses
    Vec2 ap = e.a - mv.p0;
    double t = cross(ap, ab) / den;
    double s = cross(ap, m.shift) / den;
    if (s < -sSlack || s > 1 + sSlack) return kInf;
    if (t < -kLenEps / L) return kInf;
    t = std::max(t, 0.0);
    if (t > 1.0 || t >= tBest) return kInf;
    s = std::clamp(s, 0.0, 1.0);
    Vec2 u = (1.0 / L) * m.shift;
    if (!enters(dot(u, e.n), u, s, len, e, false)) return kInf;
    *qOut = e.a + s * ab;
    return t;
  }
  if (mv.r <= kLenEps) return kInf;  // the point sits on the rotation centre
  Vec2 ac = e.a - m.centre;
  // Distance-range test: the arc's radius must lie between the edge's nearest and farthest distance.
  double r2 = mv.r * mv.r;
  double far2 = std::max(norm2(ac), norm2(e.b - m.centre));
  if (r2 > far2 * (1 + 1e-12) + kLenEps) return kInf;
  double B = dot(ac, ab);
  double C = norm2(ac) - r2;
  double disc = B * B - A * C;
  if (disc < 0) {
    // r² − dist² = disc / A; a tangent within rounding still counts as one root.
    if (-disc / A > 2.0 * mv.r * kLenEps) return kInf;
    disc = 0;
  }
  double sq = std::sqrt(disc);
  double roots[2] = {(-B - sq) / A, (-B + sq) / A};
  Vec2 r0 = mv.p0 - m.centre;
  double sign = m.dtheta > 0 ? 1.0 : -1.0;
  double adth = std::fabs(m.dtheta);
  double best = kInf;
  for (double s : roots) {
    if (s < -sSlack || s > 1 + sSlack) continue;
    s = std::clamp(s, 0.0, 1.0);
    Vec2 q = e.a + s * ab;
    Vec2 rq = q - m.centre;
    // Angle inclusion: the angle swept from the start to q, in the motion's sense, within |dθ|.
    double phi = sign * std::atan2(cross(r0, rq), dot(r0, rq));
    if (phi < 0) {
      if (-phi * mv.r <= kLenEps) phi = 0;  // already touching at the start
      else phi += kTwoPi;
    }
    double t = phi / adth;
    if (t > 1.0 || t >= tBest || t >= best) continue;
    double rn = std::sqrt(norm2(rq));
    if (rn <= 0) continue;
    Vec2 u = (sign / rn) * perpLeft(rq);
    bool curvesIn = dot(m.centre - q, e.n) < 0;
    if (!enters(dot(u, e.n), u, s, len, e, curvesIn)) continue;
    best = t;
    *qOut = q;
  }
  return best;
}

ScrewMotion inverseScrew(const ScrewMotion& m) {
  ScrewMotion r = m;
  if (m.translation) r.shift = -m.shift;
  else r.dtheta = -m.dtheta;
  return r;
}

// Per-call scratch space (no allocation in the inner loop after the first calls).
struct Scratch {
  std::vector<Vec2> wv, wn;  // object vertices and edge normals in the table frame
  std::vector<Mover> movers;
};
Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

void placeObject(const PreparedObject& obj, const Pose2& pose, std::vector<Vec2>& wv,
                 std::vector<Vec2>& wn) {
  double c = std::cos(pose.theta), s = std::sin(pose.theta);
  size_t n = obj.loops.v.size();
  wv.resize(n);
  wn.resize(n);
  Vec2 o{pose.x, pose.y};
  for (size_t i = 0; i < n; ++i) {
    wv[i] = o + rotate(obj.loops.v[i], c, s);
    wn[i] = rotate(obj.normal[i], c, s);
  }
}

EdgeRef obstacleEdge(const PreparedObstacle& ob, int k) {
  const LoopSet& L = ob.loops;
  int nx = L.next[k];
  EdgeRef e;
  e.a = L.v[k];
  e.b = L.v[nx];
  e.n = ob.normal[k];
  e.nPrev = ob.normal[L.prev[k]];
  e.nNext = ob.normal[nx];
  e.convexA = L.convex[k];
  e.convexB = L.convex[nx];
  return e;
}

EdgeRef objectEdge(const PreparedObject& obj, const std::vector<Vec2>& wv, const std::vector<Vec2>& wn,
                   int k) {
  const LoopSet& L = obj.loops;
  int nx = L.next[k];
  EdgeRef e;
  e.a = wv[k];
  e.b = wv[nx];
  e.n = wn[k];
  e.nPrev = wn[L.prev[k]];
  e.nNext = wn[nx];
  e.convexA = L.convex[k];
  e.convexB = L.convex[nx];
  return e;
}

// A vertex near an edge (within tol): the contact with its constraint normal, or nothing.
bool nearEdge(Vec2 p, const EdgeRef& e, double tol, double* s, double* gap) {
  Vec2 ab = e.b - e.a;
  double l2 = norm2(ab);
  if (l2 <= 0) return false;
  double len = std::sqrt(l2);
  double sv = dot(p - e.a, ab) / l2;
  double slack = tol / len;
  if (sv < -slack || sv > 1 + slack) return false;
  double g = dot(p - e.a, e.n);
  if (g > tol || g < -tol) return false;
  sv = std::clamp(sv, 0.0, 1.0);
  if (segDist2(p, e.a, e.b) > tol * tol * 4) return false;
  *s = sv;
  *gap = g;
  return true;
}

void markCorner(ContactConstraint& c, double s, double len, const EdgeRef& e, double tol, double sgn) {
  if (s * len <= tol && e.convexA) {
    c.corner = true;
    c.corner_normal = sgn * e.nPrev;
  } else if ((1 - s) * len <= tol && e.convexB) {
    c.corner = true;
    c.corner_normal = sgn * e.nNext;
  }
}

bool windingInside(const LoopSet& L, Vec2 p) {
  int w = 0;
  for (size_t i = 0; i < L.v.size(); ++i) {
    Vec2 a = L.v[i], b = L.v[L.next[i]];
    if (a.y <= p.y) {
      if (b.y > p.y && cross(b - a, p - a) > 0) ++w;
    } else if (b.y <= p.y && cross(b - a, p - a) < 0) {
      --w;
    }
  }
  return w != 0;
}

double boundaryDist2(const LoopSet& L, Vec2 p) {
  double d = kInf;
  for (size_t i = 0; i < L.v.size(); ++i) d = std::min(d, segDist2(p, L.v[i], L.v[L.next[i]]));
  return d;
}

} // namespace

LoopSet flattenLoops(const Polygon& poly) {
  Polygon p = poly;
  normalizeOrientation(p);
  LoopSet ls;
  addLoop(ls, p.outer);
  for (const Loop& h : p.holes) addLoop(ls, h);
  return ls;
}

ObstacleField prepareObstacles(const std::vector<Obstacle>& obstacles) {
  ObstacleField f;
  f.obstacles.reserve(obstacles.size());
  for (const Obstacle& o : obstacles) {
    PreparedObstacle po;
    po.id = o.id;
    po.loops = flattenLoops(o.polygon);
    const LoopSet& L = po.loops;
    if (L.v.empty()) continue;
    po.normal.resize(L.v.size());
    for (size_t k = 0; k < L.v.size(); ++k) po.normal[k] = outwardNormal(L.v[k], L.v[L.next[k]]);
    Box2 bb = bounds(o.polygon);
    po.centre = {0.5 * (bb.xmin + bb.xmax), 0.5 * (bb.ymin + bb.ymax)};
    for (Vec2 v : L.v) po.radius = std::max(po.radius, norm(v - po.centre));
    f.obstacles.push_back(std::move(po));
  }
  return f;
}

PreparedObject prepareObject(const Polygon& objectLocal) {
  PreparedObject o;
  o.loops = flattenLoops(objectLocal);
  const LoopSet& L = o.loops;
  o.normal.resize(L.v.size());
  for (size_t k = 0; k < L.v.size(); ++k) {
    o.normal[k] = outwardNormal(L.v[k], L.v[L.next[k]]);
    o.radius = std::max(o.radius, norm(L.v[k]));
  }
  return o;
}

std::optional<TimeOfContact> firstContact(const PreparedObject& object, const Pose2& from,
                                          const ScrewMotion& m, const ObstacleField& field) {
  Scratch& S = scratch();
  placeObject(object, from, S.wv, S.wn);
  const size_t nv = S.wv.size();
  if (nv == 0) return std::nullopt;
  Vec2 o{from.x, from.y};
  double sweep = screwSweep(m, o, object.radius);
  if (sweep <= 0) return std::nullopt;
  // Disc about the start holding the whole swept object (a chord never exceeds the diameter).
  double reach = object.radius + (m.translation ? sweep : std::min(sweep, 2.0 * (object.radius + norm(o - m.centre))));
  S.movers.resize(nv);
  Chord ch(m);
  for (size_t i = 0; i < nv; ++i) S.movers[i] = makeMover(S.wv[i], m, ch);
  ScrewMotion inv = inverseScrew(m);
  Chord chInv(inv);

  double tBest = kInf;
  TimeOfContact best;
  for (size_t oi = 0; oi < field.obstacles.size(); ++oi) {
    const PreparedObstacle& ob = field.obstacles[oi];
    // Bounding-circle culling: the obstacle against the disc the object sweeps.
    double lim = reach + ob.radius;
    if (norm2(ob.centre - o) > lim * lim) continue;
    const LoopSet& L = ob.loops;
    const size_t ne = L.v.size();
    // Type B: object vertices on arcs against obstacle edges.
    for (size_t i = 0; i < nv; ++i) {
      const Mover& mv = S.movers[i];
      double lv = mv.discRadius + ob.radius;
      if (norm2(mv.discCentre - ob.centre) > lv * lv) continue;
      for (size_t k = 0; k < ne; ++k) {
        Vec2 a = L.v[k], b = L.v[L.next[k]];
        double rr = mv.discRadius + kLenEps;
        if (outsideSegmentBox(mv.discCentre, rr, a, b) || segDist2(mv.discCentre, a, b) > rr * rr) continue;
        EdgeRef e = obstacleEdge(ob, static_cast<int>(k));
        Vec2 q;
        double t = arcSegment(mv, m, e, tBest, &q);
        if (t < tBest) {
          tBest = t;
          best.t = t;
          ContactConstraint& c = best.contact;
          c = ContactConstraint{};
          c.contact = CollisionContact{ob.id, q, 'B', static_cast<int>(i), static_cast<int>(k)};
          c.normal = e.n;
          c.gap = 0;
          c.obstacle = static_cast<int>(oi);
        }
      }
    }
    // Type A: obstacle vertices moving by the inverse motion against object edges.
    for (size_t j = 0; j < ne; ++j) {
      Vec2 qv = L.v[j];
      if (norm2(qv - o) > reach * reach) continue;
      Mover mv = makeMover(qv, inv, chInv);
      for (size_t k = 0; k < nv; ++k) {
        Vec2 a = S.wv[k], b = S.wv[object.loops.next[k]];
        double rr = mv.discRadius + kLenEps;
        if (outsideSegmentBox(mv.discCentre, rr, a, b) || segDist2(mv.discCentre, a, b) > rr * rr) continue;
        EdgeRef e = objectEdge(object, S.wv, S.wn, static_cast<int>(k));
        Vec2 q;
        double t = arcSegment(mv, inv, e, tBest, &q);
        if (t < tBest) {
          tBest = t;
          best.t = t;
          ContactConstraint& c = best.contact;
          c = ContactConstraint{};
          c.contact = CollisionContact{ob.id, qv, 'A', static_cast<int>(j), static_cast<int>(k)};
          // The object's edge normal at the time of contact, pointing into the object.
          double ang = m.translation ? 0.0 : t * m.dtheta;
          c.normal = -rotate(e.n, ang);
          c.gap = 0;
          c.obstacle = static_cast<int>(oi);
        }
      }
    }
  }
  if (tBest == kInf) return std::nullopt;
  return best;
}

std::optional<TimeOfContact> firstContact(const Polygon& objectLocal, const Pose2& from,
                                          const ScrewMotion& m, const std::vector<Obstacle>& obstacles) {
  return firstContact(prepareObject(objectLocal), from, m, prepareObstacles(obstacles));
}

std::vector<ContactConstraint> contactsAt(const PreparedObject& object, const Pose2& pose,
                                          const ObstacleField& field, double tolerance) {
  std::vector<ContactConstraint> out;
  Vec2 o{pose.x, pose.y};
  bool near = false;
  for (const PreparedObstacle& ob : field.obstacles) {
    double lim = object.radius + ob.radius + tolerance;
    if (norm2(ob.centre - o) <= lim * lim) {
      near = true;
      break;
    }
  }
  if (!near) return out;  // free space: the common case, no placement needed
  std::vector<Vec2> wv, wn;
  placeObject(object, pose, wv, wn);
  for (size_t oi = 0; oi < field.obstacles.size(); ++oi) {
    const PreparedObstacle& ob = field.obstacles[oi];
    double lim = object.radius + ob.radius + tolerance;
    if (norm2(ob.centre - o) > lim * lim) continue;
    const LoopSet& L = ob.loops;
    for (size_t i = 0; i < wv.size(); ++i) {
      double lv = ob.radius + tolerance;
      if (norm2(wv[i] - ob.centre) > lv * lv) continue;
      for (size_t k = 0; k < L.v.size(); ++k) {
        if (outsideSegmentBox(wv[i], tolerance, L.v[k], L.v[L.next[k]])) continue;
        EdgeRef e = obstacleEdge(ob, static_cast<int>(k));
        double s, g;
        if (!nearEdge(wv[i], e, tolerance, &s, &g)) continue;
        ContactConstraint c;
        c.contact = CollisionContact{ob.id, e.a + s * (e.b - e.a), 'B', static_cast<int>(i), static_cast<int>(k)};
        c.normal = e.n;
        c.gap = g;
        c.obstacle = static_cast<int>(oi);
        markCorner(c, s, norm(e.b - e.a), e, tolerance, 1.0);
        out.push_back(c);
      }
    }
    for (size_t j = 0; j < L.v.size(); ++j) {
      Vec2 qv = L.v[j];
      double lv = object.radius + tolerance;
      if (norm2(qv - o) > lv * lv) continue;
      for (size_t k = 0; k < wv.size(); ++k) {
        if (outsideSegmentBox(qv, tolerance, wv[k], wv[object.loops.next[k]])) continue;
        EdgeRef e = objectEdge(object, wv, wn, static_cast<int>(k));
        double s, g;
        if (!nearEdge(qv, e, tolerance, &s, &g)) continue;
        ContactConstraint c;
        c.contact = CollisionContact{ob.id, qv, 'A', static_cast<int>(j), static_cast<int>(k)};
        c.normal = -e.n;
        c.gap = g;
        c.obstacle = static_cast<int>(oi);
        markCorner(c, s, norm(e.b - e.a), e, tolerance, -1.0);
        out.push_back(c);
      }
    }
  }
  return out;
}

std::optional<ContactConstraint> evaluateContact(const PreparedObject& object, const Pose2& pose,
                                                 const ObstacleField& field, int obstacle,
                                                 const CollisionContact& which, double tolerance) {
  if (obstacle < 0 || obstacle >= static_cast<int>(field.obstacles.size())) return std::nullopt;
  const PreparedObstacle& ob = field.obstacles[obstacle];
  int nObj = static_cast<int>(object.loops.v.size());
  int nObs = static_cast<int>(ob.loops.v.size());
  double c = std::cos(pose.theta), sn = std::sin(pose.theta);
  Vec2 o{pose.x, pose.y};
  auto place = [&](int i) { return o + rotate(object.loops.v[i], c, sn); };
  auto placeN = [&](int i) { return rotate(object.normal[i], c, sn); };
  ContactConstraint cc;
  cc.obstacle = obstacle;
  double s, g;
  if (which.type == 'B') {
    if (which.vertex < 0 || which.vertex >= nObj || which.edge < 0 || which.edge >= nObs) return std::nullopt;
    EdgeRef e = obstacleEdge(ob, which.edge);
    if (!nearEdge(place(which.vertex), e, tolerance, &s, &g)) return std::nullopt;
    cc.contact = CollisionContact{ob.id, e.a + s * (e.b - e.a), 'B', which.vertex, which.edge};
    cc.normal = e.n;
    cc.gap = g;
    markCorner(cc, s, norm(e.b - e.a), e, tolerance, 1.0);
    return cc;
  }
  if (which.vertex < 0 || which.vertex >= nObs || which.edge < 0 || which.edge >= nObj) return std::nullopt;
  int k = which.edge, nx = object.loops.next[k], pv = object.loops.prev[k];
  EdgeRef e;
  e.a = place(k);
  e.b = place(nx);
  e.n = placeN(k);
  e.nPrev = placeN(pv);
  e.nNext = placeN(nx);
  e.convexA = object.loops.convex[k];
  e.convexB = object.loops.convex[nx];
  Vec2 qv = ob.loops.v[which.vertex];
  if (!nearEdge(qv, e, tolerance, &s, &g)) return std::nullopt;
  cc.contact = CollisionContact{ob.id, qv, 'A', which.vertex, which.edge};
  cc.normal = -e.n;
  cc.gap = g;
  markCorner(cc, s, norm(e.b - e.a), e, tolerance, -1.0);
  return cc;
}

std::vector<CollisionContact> contactsAt(const Polygon& objectLocal, const Pose2& pose,
                                         const std::vector<Obstacle>& obstacles, double tolerance) {
  std::vector<CollisionContact> out;
  for (const ContactConstraint& c :
       contactsAt(prepareObject(objectLocal), pose, prepareObstacles(obstacles), tolerance))
    out.push_back(c.contact);
  return out;
}

bool penetrates(const PreparedObject& object, const Pose2& pose, const ObstacleField& field,
                double tolerance) {
  std::vector<Vec2> wv, wn;
  placeObject(object, pose, wv, wn);
  LoopSet placed = object.loops;
  placed.v = wv;
  Vec2 o{pose.x, pose.y};
  double tol2 = tolerance * tolerance;
  for (const PreparedObstacle& ob : field.obstacles) {
    double lim = object.radius + ob.radius;
    if (norm2(ob.centre - o) > lim * lim) continue;
    const LoopSet& L = ob.loops;
    // Edges crossing with every endpoint farther than tolerance from the other edge's line.
    for (size_t i = 0; i < wv.size(); ++i) {
      Vec2 p = wv[i], q = wv[placed.next[i]];
      Vec2 pq = q - p;
      double lpq = norm(pq);
      if (lpq <= 0) continue;
      for (size_t k = 0; k < L.v.size(); ++k) {
        Vec2 a = L.v[k], b = L.v[L.next[k]];
        Vec2 ab = b - a;
        double lab = norm(ab);
        if (lab <= 0) continue;
        double dp = cross(ab, p - a) / lab, dq = cross(ab, q - a) / lab;
        if (!((dp > tolerance && dq < -tolerance) || (dp < -tolerance && dq > tolerance))) continue;
        double da = cross(pq, a - p) / lpq, db = cross(pq, b - p) / lpq;
        if ((da > tolerance && db < -tolerance) || (da < -tolerance && db > tolerance)) return true;
      }
    }
    // A vertex inside the other polygon, deeper than tolerance.
    for (Vec2 p : wv)
      if (windingInside(L, p) && boundaryDist2(L, p) > tol2) return true;
    for (Vec2 q : L.v)
      if (norm2(q - o) <= object.radius * object.radius && windingInside(placed, q) &&
          boundaryDist2(placed, q) > tol2)
        return true;
  }
  return false;
}

bool penetrates(const Polygon& objectLocal, const Pose2& pose, const std::vector<Obstacle>& obstacles,
                double tolerance) {
  return penetrates(prepareObject(objectLocal), pose, prepareObstacles(obstacles), tolerance);
}

} // namespace lcnp
