#include "core/push/push_model.h"

#include "core/util/error.h"

#include <algorithm>
#include <cmath>

namespace lcnp {

namespace {

constexpr double kHalfPi = 0.5 * kPi;

// Category codes of the contact state, compared before and after a step to find events.
enum Cat : int { kOut = -1, kNone = 0, kStick = 1, kSlidePlus = 2, kSlideMinus = 3, kVSeparate = 10, kVHold = 11, kVEdge = 12 };

int catOf(const ContactSolution& s) {
  if (s.kind == ContactKind::None) return kNone;
  if (s.kind == ContactKind::Stick) return kStick;
  return s.side > 0 ? kSlidePlus : kSlideMinus;
}

struct VertexAction {
  int action = kVSeparate;  // kVSeparate, kVHold or kVEdge
  int edge = -1;
  double lam = 0;
  ContactSolution res;
};

struct State {
  double y[4] = {0, 0, 0, 0};  // x, y, θ, feature parameter
  Pose2 pose() const { return {y[0], y[1], y[2]}; }
};

// The integrator for one push: the model, the external wrench and the warm starts.
class Integrator {
 public:
  Integrator(const PushModel& m, const Wrench& ext) : m_(m), ext_(ext) {}

  const PushModel& m_;
  Wrench ext_;
  ContactSolution warm_;

  ContactSolution face(Vec2 c, Vec2 n, Vec2 u) {
    ContactSolution s = solveFaceContact(m_.friction, c, n, u, m_.mu_contact, ext_, &warm_);
    if (s.kind != ContactKind::None) warm_ = s;
    return s;
  }
  ContactSolution stick(Vec2 c, Vec2 u) {
    ContactSolution s = solveStick(m_.friction, c, u, ext_, &warm_);
    warm_.beta = s.beta;
    return s;
  }

  bool vertexInside(int j, Vec2 u) const {
    const int nv = static_cast<int>(m_.outline.size());
    const auto& e1 = m_.edges[(j - 1 + nv) % nv];
    const auto& e2 = m_.edges[j];
    const double tol = 1e-12 * norm(u);
    if (cross(e1.t, e2.t) > 0) return dot(u, e1.n) > tol && dot(u, e2.n) > tol;
    return dot(u, e1.n) > tol || dot(u, e2.n) > tol;
  }

  // Point pusher exactly at vertex j (the force cone K_V = conv(FC(n1) ∪ FC(n2))).
  VertexAction vertexSolve(int j, Vec2 u) {
    VertexAction va;
    const int nv = static_cast<int>(m_.outline.size());
    const int i1 = (j - 1 + nv) % nv, i2 = j;
    const auto& e1 = m_.edges[i1];
    const auto& e2 = m_.edges[i2];
    if (!vertexInside(j, u)) return va;
    const Vec2 V = m_.outline[j];
    va.res = stick(V, u);
    va.action = kVHold;
    const double alpha = std::atan(m_.mu_contact);
    const bool convex = cross(e1.t, e2.t) > 0;
    const Vec2 lo_n = convex ? e1.n : e2.n, hi_n = convex ? e2.n : e1.n;
    const double span = std::atan2(cross(lo_n, hi_n), dot(lo_n, hi_n)) + 2 * alpha;
    const Vec2 lower = rotate(lo_n, -alpha);
    const double phi = wrapTwoPi(std::atan2(cross(lower, va.res.force), dot(lower, va.res.force)));
    if (span >= kTwoPi - 1e-9 || phi <= span + 1e-9) return va;
    int e, want;
    double lam;
    if (phi > span + 0.5 * (kTwoPi - span)) {
      e = i2, lam = 0.0, want = -1;  // clockwise of K_V: onto the next edge
    } else {
      e = i1, lam = 1.0, want = +1;  // counter-clockwise: onto the previous edge
    }
    ContactSolution r = face(V, m_.edges[e].n, u);
    if (r.kind != ContactKind::Slide || r.slip * want <= 0) return va;  // no consistent edge mode: hold
    va.action = kVEdge;
    va.edge = e;
    va.lam = lam;
    va.res = r;
    return va;
  }

  // Disc wedged at reflex vertex j: it leaves onto an edge whose single-contact solution rolls it
  // away from the apex; otherwise it stays (force through the disc centre).
  VertexAction apexSolve(int j, Vec2 u) {
    VertexAction va;
    const int nv = static_cast<int>(m_.outline.size());
    const int i1 = (j - 1 + nv) % nv, i2 = j;
    const Vec2 n1 = m_.edges[i1].n, n2 = m_.edges[i2].n;
    const double sp = norm(u), tol = 1e-12 * sp;
    if (!(dot(u, n1) > tol || dot(u, n2) > tol)) return va;
    va.res = stick(m_.apex[j], u);
    va.action = kVHold;
    struct Leave {
      bool ok = false;
      ContactSolution res;
      double lam = 0;
    } leave[2];
    const int es[2] = {i2, i1};
    const double lams[2] = {m_.lam_range[i2].first, m_.lam_range[i1].second};
    const int wants[2] = {+1, -1};
    for (int k = 0; k < 2; ++k) {
      const auto& E = m_.edges[es[k]];
      if (dot(u, E.n) <= tol) continue;
      ContactSolution r = face(E.a + (lams[k] * E.len) * E.t, E.n, u);
      if (r.kind != ContactKind::None && (-r.slip - r.omega * m_.radius) * wants[k] > 1e-12 * sp)
        leave[k] = {true, r, lams[k]};
    }
    int pick = -1;
    if (leave[0].ok && leave[1].ok) {
      const double alpha = std::atan(m_.mu_contact);
      const double span = std::atan2(cross(n2, n1), dot(n2, n1)) + 2 * alpha;
      const Vec2 lower = rotate(n2, -alpha);
      const Vec2 F = va.res.force;
      const double phi = wrapTwoPi(std::atan2(cross(lower, F), dot(lower, F)));
      pick = (phi > span + 0.5 * (kTwoPi - span) || phi <= 0.5 * span) ? 0 : 1;
    } else if (leave[0].ok) {
      pick = 0;
    } else if (leave[1].ok) {
      pick = 1;
    }
    if (pick >= 0) {
      va.action = kVEdge;
      va.edge = es[pick];
      va.lam = leave[pick].lam;
      va.res = leave[pick].res;
    }
    return va;
  }

  // Inward normal (table frame) of the touched face; at a vertex or apex, the pushing direction.
  Vec2 contactNormal(const ContactFeature& f, const double* y, Vec2 uh) const {
    if (f.kind == FeatureKind::Edge) return rotate(m_.edges[f.index].n, y[2]);
    if (f.kind == FeatureKind::Arc) return rotate(Vec2{-std::cos(y[3]), -std::sin(y[3])}, y[2]);
    return uh;
  }

  static void arcFrame(double phi, Vec2* n) { *n = {-std::cos(phi), -std::sin(phi)}; }

  // d(state)/d(pusher travel) for a unit pusher direction uh (table frame).
  ContactSolution rhs(const ContactFeature& f, const double* y, Vec2 uh, double* dy) {
    const double th = y[2];
    const double cth = std::cos(th), sth = std::sin(th);
    const Vec2 u = rotate(uh, cth, -sth);
    ContactSolution res;
    Vec2 c;
    double fdot = 0;
    const bool disc = m_.radius > 0;
    if (f.kind == FeatureKind::Vertex || f.kind == FeatureKind::Apex) {
      c = f.kind == FeatureKind::Vertex ? m_.outline[f.index] : m_.apex[f.index];
      res = stick(c, u);
    } else {
      Vec2 n, t;
      double scale;
      if (f.kind == FeatureKind::Edge) {
        const auto& E = m_.edges[f.index];
        c = E.a + (y[3] * E.len) * E.t;
        n = E.n;
        scale = E.len;
      } else {
        c = m_.outline[f.index];
        arcFrame(y[3], &n);
        scale = m_.radius;
      }
      t = {n.y, -n.x};
      res = face(c, n, u);
      if (res.kind == ContactKind::None) {
        dy[0] = dy[1] = dy[2] = 0;
        dy[3] = dot(u, t) / scale;
        return res;
      }
      fdot = (-res.slip - (disc ? res.omega * m_.radius : 0.0)) / scale;
    }
    const Vec2 vO = rotate(res.vc - res.omega * perpLeft(c), cth, sth);
    dy[0] = vO.x;
    dy[1] = vO.y;
    dy[2] = res.omega;
    dy[3] = fdot;
    return res;
  }

  void rk4(const ContactFeature& f, const double* y0, const double* k1, Vec2 uh, double h, double* out,
           double* k4_out = nullptr) {
    double k2[4], k3[4], k4[4], yt[4];
    for (int i = 0; i < 4; ++i) yt[i] = y0[i] + 0.5 * h * k1[i];
    rhs(f, yt, uh, k2);
    for (int i = 0; i < 4; ++i) yt[i] = y0[i] + 0.5 * h * k2[i];
    rhs(f, yt, uh, k3);
    for (int i = 0; i < 4; ++i) yt[i] = y0[i] + h * k3[i];
    rhs(f, yt, uh, k4);
    for (int i = 0; i < 4; ++i) out[i] = y0[i] + h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    if (k4_out) std::copy(k4, k4 + 4, k4_out);
  }

  double arcPhi(int j, Vec2 v) const {
    const int nv = static_cast<int>(m_.outline.size());
    const Vec2 n1 = -m_.edges[(j - 1 + nv) % nv].n;  // outward normal of the previous edge
    return m_.arc_range[j].first + std::atan2(cross(n1, v), dot(n1, v));
  }

  // Re-imposes "pusher on the contact feature" after a step. On an edge the step's finite rotation
  // is re-solved from eq. 4.10 (rotation about the step's pole that puts the pusher back on the edge
  // line, the root nearest the integrated angle); otherwise (or for a translation) the object is
  // shifted along the normal.
  void project(const ContactFeature& f, const double* y0, double* y, Vec2 P) {
    Pose2 p1{y[0], y[1], y[2]};
    if (f.kind == FeatureKind::Edge) {
      const auto& E = m_.edges[f.index];
      const double dth = y[2] - y0[2];
      bool done = false;
      if (std::abs(dth) > 1e-7) {
        // Pole p0 of the displacement pose0 → pose1 (eq. 4.16): (I − R) p0 = X1 − R X0.
        const double c = std::cos(dth), s = std::sin(dth);
        const Vec2 X0{y0[0], y0[1]}, X1{y[0], y[1]};
        const Vec2 rhs = X1 - rotate(X0, c, s);
        const double a11 = 1 - c, a12 = s, a21 = -s, a22 = 1 - c, det = a11 * a22 - a12 * a21;
        const Vec2 p0{(a22 * rhs.x - a12 * rhs.y) / det, (-a21 * rhs.x + a11 * rhs.y) / det};
        const Vec2 nh = rotate(E.n, y0[2]);
        const Vec2 Pe = transformPoint({y0[0], y0[1], y0[2]}, E.a);
        const double A = dot(nh, p0 - P);
        const double B = nh.x * (p0.y - P.y) - nh.y * (p0.x - P.x);
        const double C = dot(nh, Pe - p0) - m_.radius;
        const double R = std::sqrt(A * A + B * B);
        if (R > 0 && std::abs(C) <= R) {
          const double phi = std::atan2(B, A), del = std::acos(-C / R);
          double best = wrapPi(phi + del), other = wrapPi(phi - del);
          if (std::abs(wrapPi(other - dth)) < std::abs(wrapPi(best - dth))) best = other;
          if (std::abs(wrapPi(best - dth)) <= 1e-6 + 1e-3 * std::abs(dth)) {
            const double th = dth + wrapPi(best - dth);
            const Vec2 X = p0 + rotate(X0 - p0, th);
            p1 = {X.x, X.y, y0[2] + th};
            done = true;
          }
        }
      }
      Vec2 rho = inverseTransformPoint(p1, P);
      if (!done) {
        const double g = dot(rho - E.a, E.n) + m_.radius;  // > 0: pusher inside; shift the object by g n
        const Vec2 sh = rotate(g * E.n, p1.theta);
        p1.x += sh.x;
        p1.y += sh.y;
        rho = inverseTransformPoint(p1, P);
      }
      y[0] = p1.x, y[1] = p1.y, y[2] = p1.theta;
      y[3] = dot(rho - E.a, E.t) / E.len;
      return;
    }
    const Vec2 rho = inverseTransformPoint(p1, P);
    Vec2 shift;
    if (f.kind == FeatureKind::Arc) {
      const Vec2 v = rho - m_.outline[f.index];
      const double dv = norm(v);
      shift = ((dv - m_.radius) / dv) * v;
      y[3] = arcPhi(f.index, v);
    } else if (f.kind == FeatureKind::Vertex) {
      shift = rho - m_.outline[f.index];
    } else {
      shift = rho - m_.apex[f.index];
    }
    const Vec2 sh = rotate(shift, p1.theta);
    y[0] += sh.x;
    y[1] += sh.y;
  }

  int category(const ContactFeature& f, const double* y, Vec2 uh, ContactSolution* res_out = nullptr,
               double* dy_out = nullptr) {
    const Vec2 u = rotate(uh, -y[2]);
    if (f.kind == FeatureKind::Vertex) return vertexSolve(f.index, u).action;
    if (f.kind == FeatureKind::Apex) return apexSolve(f.index, u).action;
    double lo = 0, hi = 1;
    if (f.kind == FeatureKind::Edge && m_.radius > 0) lo = m_.lam_range[f.index].first, hi = m_.lam_range[f.index].second;
    if (f.kind == FeatureKind::Arc) lo = m_.arc_range[f.index].first, hi = m_.arc_range[f.index].second;
    if (y[3] < lo - 1e-10 || y[3] > hi + 1e-10) return kOut;
    double dy[4];
    ContactSolution r = rhs(f, y, uh, dy_out ? dy_out : dy);
    if (res_out) *res_out = r;
    return catOf(r);
  }

  // The feature the disc enters when it runs off the end of an edge or an arc.
  ContactFeature discExit(const ContactFeature& f, const double* y) const {
    const int nv = static_cast<int>(m_.outline.size());
    const int k = f.index;
    ContactFeature nf;
    if (f.kind == FeatureKind::Edge) {
      const auto [lo, hi] = m_.lam_range[k];
      const int j = y[3] > 0.5 * (lo + hi) ? (k + 1) % nv : k;
      if (m_.turn[j] < 0) return {FeatureKind::Apex, j, 0};
      return {FeatureKind::Arc, j, j != k ? m_.arc_range[j].first : m_.arc_range[j].second};
    }
    const auto [a0, a1] = m_.arc_range[k];
    if (y[3] > 0.5 * (a0 + a1)) return {FeatureKind::Edge, k, m_.lam_range[k].first};
    const int e = (k - 1 + nv) % nv;
    return {FeatureKind::Edge, e, m_.lam_range[e].second};
  }

  // Where is the pusher (point or disc centre) at P relative to the object at pose? inside → Apex
  // index −2 convention avoided: returns kind Free with index −2 for "inside", −1 for "outside".
  ContactFeature locate(const Pose2& pose, Vec2 P, double tol) const {
    const Vec2 rho = inverseTransformPoint(pose, P);
    const int nv = static_cast<int>(m_.outline.size());
    double best = 1e300;
    int bi = 0;
    double blam = 0;
    for (int i = 0; i < nv; ++i) {
      const auto& E = m_.edges[i];
      const double lam = std::clamp(dot(rho - E.a, E.t) / E.len, 0.0, 1.0);
      const double d = norm(rho - (E.a + (lam * E.len) * E.t));
      if (d < best) best = d, bi = i, blam = lam;
    }
    const double L = m_.edges[bi].len;
    const bool inside = pointInLoop(m_.outline, rho) && best > tol;
    if (m_.radius <= 0) {
      if (best <= tol) {
        if (blam * L <= tol) return {FeatureKind::Vertex, bi, 0};
        if ((1 - blam) * L <= tol) return {FeatureKind::Vertex, (bi + 1) % nv, 0};
        return {FeatureKind::Edge, bi, blam};
      }
      return {FeatureKind::Free, inside ? -2 : -1, 0};
    }
    if (inside || best < m_.radius - tol) return {FeatureKind::Free, -2, 0};
    if (best > m_.radius + tol) return {FeatureKind::Free, -1, 0};
    const auto [lo, hi] = m_.lam_range[bi];
    if (blam * L <= tol || (1 - blam) * L <= tol) {
      const int j = blam * L <= tol ? bi : (bi + 1) % nv;
      if (m_.turn[j] < 0) return {FeatureKind::Apex, j, 0};
      const auto [a0, a1] = m_.arc_range[j];
      return {FeatureKind::Arc, j, std::clamp(arcPhi(j, rho - m_.outline[j]), a0, a1)};
    }
    if ((blam - lo) * L <= tol && m_.turn[bi] < 0) return {FeatureKind::Apex, bi, 0};
    if ((hi - blam) * L <= tol && m_.turn[(bi + 1) % nv] < 0) return {FeatureKind::Apex, (bi + 1) % nv, 0};
    return {FeatureKind::Edge, bi, std::clamp(blam, lo, hi)};
  }

  Vec2 pusherPoint(const ContactFeature& f) const {
    const int nv = static_cast<int>(m_.outline.size());
    (void)nv;
    if (m_.radius <= 0) {
      if (f.kind == FeatureKind::Vertex) return m_.outline[f.index];
      const auto& E = m_.edges[f.index];
      return E.a + (f.param * E.len) * E.t;
    }
    if (f.kind == FeatureKind::Edge) {
      const auto& E = m_.edges[f.index];
      return E.a + (f.param * E.len) * E.t - m_.radius * E.n;
    }
    if (f.kind == FeatureKind::Arc) return m_.outline[f.index] + m_.radius * Vec2{std::cos(f.param), std::sin(f.param)};
    return m_.apex[f.index];
  }

  // First contact of the pusher moving from P to Q (fraction of the way and the feature).
  bool firstHit(const Pose2& pose, Vec2 P, Vec2 Q, double* frac, ContactFeature* feat) const {
    const Vec2 rho0 = inverseTransformPoint(pose, P);
    const Vec2 D = rotate(Q - P, -pose.theta);
    const double DL = norm(D);
    if (DL == 0) return false;
    const Vec2 uo = (1.0 / DL) * D;
    const int nv = static_cast<int>(m_.outline.size());
    double bt = 1e300;
    ContactFeature bf;
    auto offer = [&](double tt, ContactFeature f) {
      if (tt < bt) bt = tt, bf = f;
    };
    if (m_.radius <= 0) {
      struct Hit {
        double tt;
        int i;
        double mu;
      };
      std::vector<Hit> hits;
      for (int i = 0; i < nv; ++i) {
        const auto& E = m_.edges[i];
        const Vec2 Ev = E.b - E.a;
        const double den = cross(D, Ev);
        if (std::abs(den) <= 1e-14 * DL * E.len) continue;
        const Vec2 w = E.a - rho0;
        const double tt = cross(w, Ev) / den, mu = cross(w, D) / den;
        const double tolm = m_.tol_on / E.len;
        if (tt >= -1e-12 && tt <= 1 + 1e-12 && mu >= -tolm && mu <= 1 + tolm) hits.push_back({std::max(tt, 0.0), i, mu});
      }
      std::sort(hits.begin(), hits.end(), [](const Hit& a, const Hit& b) { return a.tt < b.tt || (a.tt == b.tt && a.i < b.i); });
      for (const Hit& h : hits) {
        const auto& E = m_.edges[h.i];
        int j;
        if (h.mu * E.len <= m_.tol_on) {
          j = h.i;
        } else if ((1 - h.mu) * E.len <= m_.tol_on) {
          j = (h.i + 1) % nv;
        } else {
          if (dot(uo, E.n) > 1e-12) {
            *frac = std::min(h.tt, 1.0);
            *feat = {FeatureKind::Edge, h.i, h.mu};
            return true;
          }
          continue;
        }
        if (vertexInside(j, uo)) {
          *frac = std::min(h.tt, 1.0);
          *feat = {FeatureKind::Vertex, j, 0};
          return true;
        }
      }
      return false;
    }
    const double r = m_.radius;
    for (int i = 0; i < nv; ++i) {
      const auto& E = m_.edges[i];
      if (dot(uo, E.n) <= 1e-12) continue;
      const double tt = (dot(rho0 - E.a, E.n) + r) / (-dot(D, E.n));
      if (!(tt >= -1e-12 && tt <= 1 + 1e-12)) continue;
      const double lam = dot(rho0 + tt * D - E.a, E.t) / E.len;
      const auto [lo, hi] = m_.lam_range[i];
      const double tolm = m_.tol_on / E.len;
      if (lam >= lo - tolm && lam <= hi + tolm) {
        int j = -1;
        if (lam - lo <= tolm) j = i;
        else if (hi - lam <= tolm) j = (i + 1) % nv;
        if (j >= 0 && m_.turn[j] < 0) offer(std::max(tt, 0.0), {FeatureKind::Apex, j, 0});
        else offer(std::max(tt, 0.0), {FeatureKind::Edge, i, std::clamp(lam, lo, hi)});
      }
    }
    for (int j = 0; j < nv; ++j) {
      if (m_.turn[j] < 0) continue;
      const auto [a0, a1] = m_.arc_range[j];
      const Vec2 w = rho0 - m_.outline[j];
      const double b = dot(D, w), c = dot(w, w) - r * r;
      const double disc = b * b - DL * DL * c;
      if (b >= 0 || disc < 0) continue;
      const double tt = (-b - std::sqrt(disc)) / (DL * DL);
      if (!(tt >= -1e-12 && tt <= 1 + 1e-12)) continue;
      const Vec2 v = w + tt * D;
      if (dot(uo, v) >= -1e-12 * r) continue;
      const double ph = arcPhi(j, v);
      if (ph >= a0 - 1e-12 && ph <= a1 + 1e-12) offer(std::max(tt, 0.0), {FeatureKind::Arc, j, std::clamp(ph, a0, a1)});
    }
    if (bt > 1e299) return false;
    *frac = std::min(bt, 1.0);
    *feat = bf;
    return true;
  }
};

// Phases shorter than this (a touch of the cone edge at one instant) do not change the push's mode.
constexpr double kModeMinTravel = 1e-9;
// Minimum step after an event, as a fraction of the integration step.
constexpr double kMinStepFraction = 1e-3;
// Event location by bisection to this fraction of a step. It must stay far below the on-boundary
// tolerance (1e-9 of the size): a pusher stopped short of an edge's end by more would meet the edge
// it just left again.
constexpr double kEventTol = 1e-12;
// Free-space step control: local error bound per step (metres, angles scaled by the object size) and
// the largest step as a multiple of the fixed one.
constexpr double kStepTol = 1e-9;
constexpr double kMaxStepFactor = 8.0;

ContactMode modeOf(double stick_travel, double slide_travel, bool contact) {
  bool stick = stick_travel > kModeMinTravel, slide = slide_travel > kModeMinTravel;
  if (!stick && !slide && contact) (stick_travel >= slide_travel ? stick : slide) = true;
  if (stick && slide) return ContactMode::Mixed;
  if (stick) return ContactMode::Stick;
  if (slide) return ContactMode::Slide;
  return ContactMode::None;
}

// One straight segment of a push, continuing from `feat` (carried across polyline segments).
struct SegmentOut {
  double stick = 0, slide = 0;  // pusher travel in each mode
};

void pushSegment(Integrator& I, State& st, ContactFeature& feat, Vec2 P0, Vec2 delta, const FreePushOptions& opt,
                 FreePushResult& out, SegmentOut& so) {
  const PushModel& m = I.m_;
  const double S = norm(delta);
  if (S == 0) return;
  const Vec2 uh = (1.0 / S) * delta;
  auto Ppos = [&](double s) { return P0 + s * uh; };
  double s = 0;
  int stalls = 0;
  auto record = [&](ContactMode md) {
    if (opt.record_steps) out.result.steps.push_back({st.pose(), Ppos(s), md});
  };
  // The solve at the end of an accepted step is the next step's first stage (and its category).
  bool cached = false;
  int cat_c = kNone;
  ContactSolution res_c;
  double k1_c[4];
  // The shortest step taken after an event that flips the contact state at once (chatter at a
  // stick/slide boundary, often while an obstacle pushes back every step): the bisection must not
  // shrink the push into ever smaller steps.
  const double h_min = std::max(kMinStepFraction * opt.step, 1e-12 * S);
  // Hard bound on iterations: S / h_min steps of progress plus as many events. Reaching it ends the
  // push at the last valid pose, flagged `stalled`.
  const long max_iter = 2 * static_cast<long>(std::ceil(S / h_min)) + 1000;
  // Steps grow above opt.step in smooth phases, except under a pose-dependent wrench (penalty forces
  // change with every step); a step the contact response changes is redone at opt.step.
  const bool adaptive = !opt.external_at;
  double h_free = opt.step;
  for (long iter = 0;; ++iter) {
    if (iter >= max_iter) {
      out.stalled = true;
      break;
    }
    const bool use_cache = cached;
    cached = false;
    const double rem = S - s;
    if (rem <= 1e-13 * S) break;
    if (stalls > 50) {
      out.stalled = true;
      break;
    }
    if (feat.kind == FeatureKind::Free) {
      double frac;
      ContactFeature hit;
      if (!I.firstHit(st.pose(), Ppos(s), Ppos(S), &frac, &hit)) {
        s = S;
        record(ContactMode::None);
        break;
      }
      if (stalls > 3 && frac * rem < h_min) {
        // Grazing: the pusher runs along an edge line through a vertex, and the hit and the
        // vertex solve disagree at round-off on whether it moves in. Nothing is pushed: move on.
        s += std::min(h_min, rem);
        continue;
      }
      s += frac * rem;
      feat = hit;
      st.y[3] = hit.param;
      continue;
    }
    if (opt.external_at) I.ext_ = opt.external_at(st.pose());
    ContactSolution res0;
    int cat0;
    if (feat.kind == FeatureKind::Vertex || feat.kind == FeatureKind::Apex) {
      const Vec2 u = rotate(uh, -st.y[2]);
      VertexAction va = feat.kind == FeatureKind::Vertex ? I.vertexSolve(feat.index, u) : I.apexSolve(feat.index, u);
      if (va.action == kVSeparate) {
       
        out.result.slipped_off = true;
        feat = {};
        ++stalls;
        continue;
      }
      if (va.action == kVEdge) {
        ++out.corner_turns;
       
        feat = {FeatureKind::Edge, va.edge, va.lam};
        st.y[3] = va.lam;
        ++stalls;
        continue;
      }
      res0 = va.res;
      cat0 = kVHold;
    } else {
      if (use_cache) {
        cat0 = cat_c;
        res0 = res_c;
      } else {
        cat0 = I.category(feat, st.y, uh, &res0, k1_c);
      }
      if (cat0 == kOut) cat0 = kNone;  // numerically at the very end: handled by the event below
      if (res0.kind == ContactKind::None) {
       
        if (feat.kind == FeatureKind::Arc) out.result.slipped_off = true;
        else out.separated = true;
        feat = {};
        ++stalls;
        continue;
      }
    }
    out.result.contact = true;
    const bool is_stick = res0.kind == ContactKind::Stick;
    const bool face = feat.kind == FeatureKind::Edge || feat.kind == FeatureKind::Arc;
    double h = std::min(adaptive && face ? h_free : opt.step, rem);
    double k1[4];
    if (feat.kind == FeatureKind::Edge || feat.kind == FeatureKind::Arc) std::copy(k1_c, k1_c + 4, k1);
    else I.rhs(feat, st.y, uh, k1);
    const State y0 = st;
    double k4[4];
    auto adv = [&](double hh, State& o) {
      I.rk4(feat, y0.y, k1, uh, hh, o.y, k4);
      I.project(feat, y0.y, o.y, Ppos(s + hh));
    };
    State y1;
    adv(h, y1);
    ContactSolution res1;
    double k1_next[4];
    int cat1 = I.category(feat, y1.y, uh, &res1, k1_next);
    if (adaptive && face && cat1 == cat0) {
      // Step control in free space: h/6 |k4 − f(y1)| (k4 is evaluated at the 2nd-order point
      // y0 + h k3) bounds the local error of a 3rd-order solution — a safe over-estimate of RK4's.
      // Steps never fall below the fixed step, so accuracy never drops beneath it.
      const double sc[4] = {1.0, 1.0, m.size, face && feat.kind == FeatureKind::Edge ? m.edges[feat.index].len : m.radius};
      double err = 0;
      for (int i = 0; i < 4; ++i) err = std::max(err, std::abs(k4[i] - k1_next[i]) * sc[i]);
      err *= h / 6.0;
      if (err > kStepTol && h > opt.step * (1 + 1e-12)) {
        h_free = std::max(opt.step, h * std::max(0.25, 0.9 * std::pow(kStepTol / err, 0.25)));
        cached = use_cache;  // redo from the same state: its first stage still holds
        continue;
      }
      h_free = std::clamp(h * std::min(2.0, 0.9 * std::pow(kStepTol / std::max(err, 1e-300), 0.25)), opt.step,
                          kMaxStepFactor * opt.step);
    }
    ContactFeature next = feat;
    bool changed = false;
    double h_old = -1;  // travel in the starting mode when the step runs through an event
    if (cat1 != cat0) {
      double lo = 0, hi = h;
      State ylo = y0, yhi = y1;
      bool located = false;
      {
        // Locate the event first on the step's cubic Hermite dense output (one solve per probe
        // instead of four), then confirm the bracket with two exact RK4 steps.
        double k_end[4];
        if ((feat.kind == FeatureKind::Edge || feat.kind == FeatureKind::Arc) && cat1 != kOut)
          std::copy(k1_next, k1_next + 4, k_end);
        else
          I.rhs(feat, y1.y, uh, k_end);
        auto dense = [&](double hh, State& o) {
          const double t = hh / h, t2 = t * t, t3 = t2 * t;
          const double a0 = 2 * t3 - 3 * t2 + 1, b0 = (t3 - 2 * t2 + t) * h, a1 = -2 * t3 + 3 * t2,
                       b1 = (t3 - t2) * h;
          for (int i = 0; i < 4; ++i) o.y[i] = a0 * y0.y[i] + b0 * k1[i] + a1 * y1.y[i] + b1 * k_end[i];
          I.project(feat, y0.y, o.y, Ppos(s + hh));
        };
        double dlo = 0, dhi = h;
        for (int it = 0; it < 48 && dhi - dlo > kEventTol * h + 1e-16; ++it) {
          const double mid = 0.5 * (dlo + dhi);
          State ym;
          dense(mid, ym);
          (I.category(feat, ym.y, uh) == cat0 ? dlo : dhi) = mid;
        }
        State a, b;
        if (dlo > 0) adv(dlo, a); else a = y0;
        adv(dhi, b);
        if ((dlo == 0 || I.category(feat, a.y, uh) == cat0) && I.category(feat, b.y, uh) != cat0) {
          lo = dlo, hi = dhi, ylo = a, yhi = b;
          located = true;
        }
      }
      // Otherwise bisection on exact steps to kEventTol of a step.
      for (int it = 0; it < 48 && !located; ++it) {
        if (hi - lo <= kEventTol * h + 1e-16) break;
        const double mid = 0.5 * (lo + hi);
        State ym;
        adv(mid, ym);
        if (I.category(feat, ym.y, uh) == cat0) lo = mid, ylo = ym;
        else hi = mid, yhi = ym;
      }
      const bool at_end = (feat.kind == FeatureKind::Edge || feat.kind == FeatureKind::Arc) &&
                          I.category(feat, yhi.y, uh) == kOut;
      if (at_end) {
        h = lo;
        y1 = ylo;
        if (m.radius > 0) {
          next = I.discExit(feat, yhi.y);
        } else {
          const int nv = static_cast<int>(m.outline.size());
          next = {FeatureKind::Vertex, yhi.y[3] > 0.5 ? (feat.index + 1) % nv : feat.index, 0};
        }
        changed = true;
      } else if (hi < h_min && h > h_min) {
        // The state flips at once: take the minimum step through the event (the right-hand side
        // is re-solved at every RK4 stage, so the step follows the true piecewise dynamics).
        h_old = hi;
        h = h_min;
        adv(h, y1);
        cat1 = I.category(feat, y1.y, uh);
      } else {
        h = hi;
        y1 = yhi;
      }
    }
    // Obstacles: the contact response may change where the object ends this step.
    if (opt.hook) {
      Pose2 to = y1.pose();
      PusherMotion pm{Ppos(s), Ppos(s + h), I.contactNormal(feat, y0.y, uh)};
      if (opt.hook(y0.pose(), to, pm)) {
        if (h > opt.step * (1 + 1e-12)) {
          // A contact response on a grown step: redo it at the fixed step (the response sees the
          // same motions as without step control).
          h_free = opt.step;
          cached = use_cache;
          continue;
        }
        h_free = opt.step;
        ++out.hooked_steps;
        (is_stick ? so.stick : so.slide) += h;
        s += h;
        out.result.pusher_travel += h;
        st = y0;
        st.y[0] = to.x, st.y[1] = to.y, st.y[2] = to.theta;
        record(is_stick ? ContactMode::Stick : ContactMode::Slide);
        ContactFeature f = I.locate(st.pose(), Ppos(s), std::max(m.tol_on, opt.jam_tolerance));
        if (f.kind == FeatureKind::Free && f.index == -2) {
          out.jammed = true;  // the object cannot give way: the pusher stalls here
          return;
        }
        feat = f.kind == FeatureKind::Free ? ContactFeature{} : f;
        st.y[3] = feat.param;
        stalls = h <= 1e-15 * S ? stalls + 1 : 0;
        if (opt.external_at) I.ext_ = opt.external_at(st.pose());
        continue;
      }
    }
    stalls = h <= 1e-15 * S ? stalls + 1 : 0;
    if (h_old >= 0) {
      // Through an event: the starting mode for its share, the new one for the rest.
      (is_stick ? so.stick : so.slide) += h_old;
      if (cat1 == kStick) so.stick += h - h_old;
      else if (cat1 == kSlidePlus || cat1 == kSlideMinus) so.slide += h - h_old;
    } else {
      (is_stick ? so.stick : so.slide) += h;
    }
    s += h;
    out.result.pusher_travel += h;
    st = y1;
    if (changed) {
      feat = next;
      if (feat.kind == FeatureKind::Vertex || feat.kind == FeatureKind::Apex) {
        I.project(feat, st.y, st.y, Ppos(s));
      } else {
        st.y[3] = feat.param;
        I.project(feat, st.y, st.y, Ppos(s));
      }
    }
    record(is_stick ? ContactMode::Stick : ContactMode::Slide);
    if (!changed && cat1 == cat0 && cat1 != kOut && (feat.kind == FeatureKind::Edge || feat.kind == FeatureKind::Arc)) {
      cached = true;
      cat_c = cat1;
      res_c = res1;
      std::copy(k1_next, k1_next + 4, k1_c);
    }
  }
  feat.param = st.y[3];
}

} // namespace

PushModel makePushModel(const Loop& outline_in, const SupportSet& support, double mu_contact, double pusher_radius,
                        double mu_support) {
  PushModel m;
  m.outline = outline_in;
  if (m.outline.size() < 3) throw InputError("", "", "the pushed object's outline needs at least 3 vertices");
  if (signedArea(m.outline) < 0) std::reverse(m.outline.begin(), m.outline.end());
  const int nv = static_cast<int>(m.outline.size());
  for (int i = 0; i < nv; ++i) {
    PushModel::Edge e;
    e.a = m.outline[i];
    e.b = m.outline[(i + 1) % nv];
    e.len = norm(e.b - e.a);
    if (!(e.len > 0)) throw InputError("", "", "the pushed object's outline has a zero-length edge " + std::to_string(i));
    e.t = (1.0 / e.len) * (e.b - e.a);
    e.n = perpLeft(e.t);
    m.edges.push_back(e);
  }
  Polygon p;
  p.outer = m.outline;
  const Vec2 cen = areaCentroid(p);
  for (Vec2 v : m.outline) m.size = std::max(m.size, norm(v - cen));
  m.tol_on = 1e-9 * m.size;
  if (!(mu_contact >= 0)) throw InputError("", "", "mu_contact must be >= 0");
  if (!(mu_support > 0)) throw InputError("", "", "mu_support must be > 0");
  m.mu_contact = mu_contact;
  m.mu_support = mu_support;
  setSupport(m, support);
  m.turn.resize(nv);
  for (int j = 0; j < nv; ++j) {
    const Vec2 t1 = m.edges[(j - 1 + nv) % nv].t, t2 = m.edges[j].t;
    m.turn[j] = std::atan2(cross(t1, t2), dot(t1, t2));
  }
  if (!(pusher_radius >= 0)) throw InputError("", "", "pusher radius must be >= 0");
  m.radius = pusher_radius;
  m.lam_range.assign(nv, {0.0, 1.0});
  m.arc_range.assign(nv, {0.0, 0.0});
  m.apex.assign(nv, Vec2{});
  if (m.radius > 0) {
    const double r = m.radius;
    for (int i = 0; i < nv; ++i) {
      const int j = (i + 1) % nv;
      const double L = m.edges[i].len;
      const double lo = m.turn[i] >= 0 ? 0.0 : r * std::tan(-0.5 * m.turn[i]) / L;
      const double hi = m.turn[j] >= 0 ? 1.0 : 1.0 - r * std::tan(-0.5 * m.turn[j]) / L;
      if (!(lo < hi))
        throw InputError("", "", "pusher radius " + std::to_string(r) + " too large: the offset of edge " +
                                     std::to_string(i) + " vanishes next to a reflex vertex");
      m.lam_range[i] = {lo, hi};
    }
    for (int j = 0; j < nv; ++j) {
      const Vec2 n1 = -m.edges[(j - 1 + nv) % nv].n, n2 = -m.edges[j].n;
      if (m.turn[j] >= 0) {
        const double lo = std::atan2(n1.y, n1.x);
        m.arc_range[j] = {lo, lo + m.turn[j]};
      } else {
        m.apex[j] = m.outline[j] + (r / (1.0 + dot(n1, n2))) * (n1 + n2);
      }
    }
  }
  return m;
}

void setSupport(PushModel& m, const SupportSet& support) {
  m.support = support;
  m.friction = FrictionModel(support, m.mu_support);
  if (m.friction.points.empty()) throw InputError("", "", "the support has no point with a positive weight");
  double wsum = 0;
  m.centre_of_friction = {};
  for (size_t i = 0; i < m.friction.points.size(); ++i) {
    m.centre_of_friction += m.friction.a[i] * m.friction.points[i];
    wsum += m.friction.a[i];
  }
  m.centre_of_friction = (1.0 / wsum) * m.centre_of_friction;
}

PushModel makePushModel(const Polygon& object, const PushParams& params, std::mt19937_64& rng) {
  return makePushModel(object.outer, makeSupport(object, params.support, rng), params.mu_contact, params.pusher_radius,
                       params.mu_support);
}

FreePushResult pushPath(const PushModel& m, const Pose2& pose, const std::vector<Vec2>& path, const FreePushOptions& opt) {
  FreePushResult out;
  out.result.before = pose;
  out.result.after = pose;
  out.path_poses.push_back(pose);
  if (path.size() < 2) return out;
  Integrator I(m, opt.external_at ? opt.external_at(pose) : opt.external);
  State st;
  st.y[0] = pose.x, st.y[1] = pose.y, st.y[2] = pose.theta;
  ContactFeature feat = I.locate(pose, path[0], m.tol_on);
  if (feat.kind == FeatureKind::Free && feat.index == -2) {
    out.start_inside = true;
    return out;
  }
  Vec2 P0 = path[0];
  if (feat.kind != FeatureKind::Free) {
    st.y[3] = feat.param;
    P0 = transformPoint(pose, I.pusherPoint(feat));  // snap onto the boundary
  } else {
    feat = {};
  }
  SegmentOut so;
  for (size_t k = 0; k + 1 < path.size(); ++k) {
    const Vec2 start = k == 0 ? P0 : path[k];
    const Vec2 d = path[k + 1] - start;
    if (d.x != 0 || d.y != 0) pushSegment(I, st, feat, start, d, opt, out, so);
    out.path_poses.push_back(st.pose());
    if (out.jammed) break;
  }
  out.result.after = st.pose();
  out.result.mode = modeOf(so.stick, so.slide, out.result.contact);
  out.end_feature = feat;
  return out;
}

FreePushResult pushFree(const PushModel& m, const Pose2& pose, const PushAction& action, const FreePushOptions& opt) {
  FreePushResult r = pushPath(m, pose, {action.start, action.start + action.delta}, opt);
  r.path_poses.clear();
  return r;
}

InstantPush instantPush(const PushModel& m, const Pose2& pose, Vec2 pusher, Vec2 dir, const Wrench& ext) {
  InstantPush ip;
  Integrator I(m, ext);
  ContactFeature f = I.locate(pose, pusher, m.tol_on);
  ip.feature = f;
  if (f.kind == FeatureKind::Free || norm(dir) == 0) return ip;
  const Vec2 uh = normalized(dir);
  const Vec2 u = rotate(uh, -pose.theta);
  ContactSolution res;
  Vec2 c;
  if (f.kind == FeatureKind::Vertex || f.kind == FeatureKind::Apex) {
    c = f.kind == FeatureKind::Vertex ? m.outline[f.index] : m.apex[f.index];
    VertexAction va = f.kind == FeatureKind::Vertex ? I.vertexSolve(f.index, u) : I.apexSolve(f.index, u);
    res = va.res;
    if (va.action == kVSeparate) res = {};
  } else {
    double y[4] = {pose.x, pose.y, pose.theta, f.param}, dy[4];
    res = I.rhs(f, y, uh, dy);
    if (f.kind == FeatureKind::Edge) c = m.edges[f.index].a + (f.param * m.edges[f.index].len) * m.edges[f.index].t;
    else c = m.outline[f.index];
  }
  ip.kind = res.kind;
  ip.contact_point = transformPoint(pose, c);
  if (res.kind == ContactKind::None) return ip;
  ip.velocity = rotate(res.vc - res.omega * perpLeft(c), pose.theta);
  ip.omega = res.omega;
  ip.contact_force = rotate(res.force, pose.theta);
  Vec2 icr;
  if (icrOf(c, res.vc, res.omega, &icr)) {
    ip.has_icr = true;
    ip.icr = transformPoint(pose, icr);
  }
  return ip;
}

} // namespace lcnp
