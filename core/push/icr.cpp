#include "core/push/icr.h"

#include <Eigen/Dense>
#include <boost/math/tools/roots.hpp>

#include <algorithm>
#include <cmath>
#include <optional>
#include <cstdint>
#include <limits>

namespace lcnp {

namespace {

constexpr double kHalfPi = 0.5 * kPi;

// |a| without std::hypot's overflow care (these are unit-scale vectors; hypot is slow in the inner loops).
inline double len(Vec2 a) { return std::sqrt(norm2(a)); }
inline Vec2 unitOf(Vec2 a) {
  const double l = len(a);
  return l > 0 ? Vec2{a.x / l, a.y / l} : Vec2{};
}

// Absolute tolerance on an angle bracket for TOMS 748.
struct AngleTol {
  double eps;
  bool operator()(double a, double b) const { return std::abs(b - a) <= eps; }
};

// Friction moment about c (Σ a_i r_i × v̂_i, eq. 4.9 up to sign) minus the external moment, and its
// β-derivative, for the twist (cos β m, sin β / L) — β ∈ [−π/2, π/2] covers every ICR on the line
// through c perpendicular to m, translation at β = 0.
struct MomentFn {
  const FrictionModel& fm;
  Vec2 c, m;
  double mext;
  double value(double beta) const {
    const double cb = std::cos(beta), sb = std::sin(beta) / fm.size;
    double h = 0;
    for (size_t i = 0; i < fm.points.size(); ++i) {
      const Vec2 r = fm.points[i] - c;
      const Vec2 v = cb * m + sb * perpLeft(r);
      const double len = std::sqrt(norm2(v));
      if (len > 0) h += fm.a[i] * cross(r, v) / len;
    }
    return h - mext;
  }
  std::pair<double, double> valueAndSlope(double beta) const {
    const double cb = std::cos(beta), sb = std::sin(beta);
    const double w = sb / fm.size, dw = cb / fm.size;
    double h = 0, dh = 0;
    for (size_t i = 0; i < fm.points.size(); ++i) {
      const Vec2 r = fm.points[i] - c;
      const Vec2 jr = perpLeft(r);
      const Vec2 v = cb * m + w * jr;
      const Vec2 dv = (-sb) * m + dw * jr;
      const double len2 = norm2(v);
      if (len2 <= 0) continue;
      const double len = std::sqrt(len2);
      const double rv = cross(r, v);
      h += fm.a[i] * rv / len;
      // d/dβ (r × v / |v|) = (r × v' |v|² − (r × v)(v · v')) / |v|³
      dh += fm.a[i] * (cross(r, dv) * len2 - rv * dot(v, dv)) / (len2 * len);
    }
    return {h - mext, dh};
  }
};

Vec2 frictionForce(const FrictionModel& fm, Vec2 c, Vec2 m, double beta) {
  // Direction only matters: (cos β m, sin β / L J r) ∝ (m, ω J r) with ω = tan β / L.
  const bool pivot_c = std::abs(beta) >= 0.5 * kPi - 1e-12;
  const double cb = pivot_c ? std::cos(beta) : 1.0, sb = pivot_c ? std::sin(beta) / fm.size : std::tan(beta) / fm.size;
  Vec2 f{};
  for (size_t i = 0; i < fm.points.size(); ++i) {
    const Vec2 v = cb * m + sb * perpLeft(fm.points[i] - c);
    const double len = std::sqrt(norm2(v));
    if (len > 0) f += (fm.a[i] / len) * v;
  }
  return f;
}

} // namespace

Wrench pointForcesWrench(const std::vector<Vec2>& points, const std::vector<Vec2>& forces) {
  Wrench w;
  for (size_t i = 0; i < points.size() && i < forces.size(); ++i) {
    w.force += forces[i];
    w.moment += cross(points[i], forces[i]);
  }
  return w;
}

FrictionModel::FrictionModel(const SupportSet& s, double mu_scale) {
  size = 0;
  for (size_t i = 0; i < s.points.size(); ++i) {
    if (!(s.weights[i] > 0)) continue;
    points.push_back(s.points[i]);
    a.push_back(mu_scale * s.weights[i]);
    size = std::max(size, len(s.points[i]));
  }
  if (size <= 0) size = 1;
}

MotionSolve solveMotion(const FrictionModel& fm, Vec2 c, Vec2 m, const Wrench& ext, double beta_guess) {
  MomentFn f{fm, c, m, ext.moment - cross(c, ext.force)};
  MotionSolve out;
  double scale = 0;
  for (double ai : fm.a) scale += ai;
  scale *= fm.size;
  double beta = NAN;
  if (std::isfinite(beta_guess) && std::abs(beta_guess) < kHalfPi) {
    // Warm start (the previous integration stage): Newton on the monotone moment g(ω) in ω itself
    // (no trigonometry), g' = Σ a (r·v)²/|v|³ > 0. A stall (next to a kink, the ICR on a support
    // point) falls back to TOMS 748 below.
    const double mext = f.mext;
    double w = std::tan(beta_guess) / fm.size;
    for (int it = 0; it < 8; ++it) {
      double g = -mext, dg = 0;
      for (size_t i = 0; i < fm.points.size(); ++i) {
        const Vec2 r = fm.points[i] - c;
        const Vec2 v = m + w * perpLeft(r);
        const double len2 = norm2(v);
        if (len2 <= 0) continue;
        const double inv = 1.0 / std::sqrt(len2);
        const double rv = dot(r, v);
        g += fm.a[i] * cross(r, v) * inv;
        dg += fm.a[i] * rv * rv * inv * inv * inv;
      }
      if (std::abs(g) <= 1e-13 * scale) {
        beta = std::atan(w * fm.size);
        out.iterations = it + 1;
        break;
      }
      if (!(dg > 0)) break;
      const double step = g / dg;
      if (!(std::abs(step) * fm.size < 0.5)) break;
      w -= step;
    }
  }
  if (std::isnan(beta)) {
    // Cold: the sign at translation gives the sense of rotation (Mason's voting rule predicts it)
    // and so the half of the bracket holding the root.
    double lo = -kHalfPi, hi = kHalfPi;
    const double h0 = f.value(0.0);
    if (std::abs(h0) <= 1e-15 * scale) {
      lo = hi = 0;  // a tie: pure translation
    } else if (h0 < 0) {
      lo = 0;
    } else {
      hi = 0;
    }
    if (lo == hi) {
      beta = 0;
    } else {
      const double fl = lo == 0 ? h0 : f.value(lo), fh = hi == 0 ? h0 : f.value(hi);
      if (fh <= 0) {
        beta = hi;  // the external moment overwhelms friction: pivot about c
      } else if (fl >= 0) {
        beta = lo;
      } else {
        std::uintmax_t it = 100;
        auto r = boost::math::tools::toms748_solve([&](double b) { return f.value(b); }, lo, hi, fl, fh,
                                                   AngleTol{1e-15}, it);
        beta = 0.5 * (r.first + r.second);
        out.iterations += static_cast<int>(it);
      }
    }
  }
  out.beta = beta;
  const double cb = std::cos(beta);
  out.omega = std::abs(cb) < 1e-300 ? std::copysign(1e300, beta) : std::tan(beta) / fm.size;
  out.force = frictionForce(fm, c, m, beta) - ext.force;
  return out;
}

namespace {
// Sliding with the contact force along d: the twist (v_c = d + s J d, ω = w / L) at which the
// friction force is parallel to d and the friction moment about c balances — the stationary point
// of P − external power on v_c · d = 1. Newton from a warm start; false when it does not converge
// (a kink: the ICR on a support point), and the caller uses the exact ψ bisection instead.
bool slideNewton(const FrictionModel& fm, Vec2 c, Vec2 d, const Wrench& ext, double* s_io, double* w_io) {
  const Vec2 e = perpLeft(d);
  const double L = fm.size;
  const double mext = ext.moment - cross(c, ext.force);
  const double fe = dot(ext.force, e);
  double sc = 0;
  for (double ai : fm.a) sc += ai;
  double s = *s_io, w = *w_io;
  for (int it = 0; it < 16; ++it) {
    double gs = -fe, gw = -mext / L, hss = 0, hsw = 0, hww = 0;
    const Vec2 vc = d + s * e;
    for (size_t i = 0; i < fm.points.size(); ++i) {
      const Vec2 r = fm.points[i] - c;
      const Vec2 jr = (1.0 / L) * perpLeft(r);
      const Vec2 v = vc + w * jr;
      const double len2 = norm2(v);
      if (len2 < 1e-24) return false;  // on a kink
      const double len = std::sqrt(len2), inv = 1.0 / len;
      const double ce = cross(e, v) * inv, cj = cross(jr, v) * inv;
      gs += fm.a[i] * dot(v, e) * inv;
      gw += fm.a[i] * dot(v, jr) * inv;
      const double k = fm.a[i] * inv;
      hss += k * ce * ce;
      hsw += k * ce * cj;
      hww += k * cj * cj;
    }
    const double det = hss * hww - hsw * hsw;
    if (!(det > 1e-300)) return false;
    const double ds = -(hww * gs - hsw * gw) / det, dw = -(-hsw * gs + hss * gw) / det;
    if (!std::isfinite(ds) || !std::isfinite(dw) || std::abs(ds) > 0.5 || std::abs(dw) > 0.5) return false;
    s += ds;
    w += dw;
    if (std::abs(ds) + std::abs(dw) < 1e-13 && std::abs(gs) + std::abs(gw) < 1e-9 * sc) {
      *s_io = s;
      *w_io = w;
      return true;
    }
  }
  return false;
}
} // namespace

int votingRuleSense(Vec2 c, Vec2 n, Vec2 push_dir, double mu_c, Vec2 com, double tol) {
  const double alpha = std::atan(mu_c);
  const Vec2 rays[3] = {rotate(n, alpha), rotate(n, -alpha), unitOf(push_dir)};
  const Vec2 w = com - c;
  int votes = 0;
  for (Vec2 d : rays) {
    const double s = cross(d, w);
    if (std::abs(s) > tol * len(w)) votes += s > 0 ? 1 : -1;
  }
  return votes > 0 ? 1 : (votes < 0 ? -1 : 0);
}

bool icrOf(Vec2 c, Vec2 vc, double omega, Vec2* icr) {
  if (std::abs(omega) < 1e-14 * len(vc) || omega == 0) return false;
  *icr = c + (1.0 / omega) * perpLeft(vc);
  return true;
}

ContactSolution solveStick(const FrictionModel& fm, Vec2 c, Vec2 u, const Wrench& ext, const ContactSolution* guess) {
  ContactSolution s;
  const double sp = len(u);
  if (sp <= 0) return s;
  MotionSolve ms = solveMotion(fm, c, (1.0 / sp) * u, ext, guess ? guess->beta : NAN);
  s.kind = ContactKind::Stick;
  s.vc = u;
  s.omega = ms.omega * sp;
  s.force = ms.force;
  s.beta = ms.beta;
  return s;
}

// Force angle γ(ψ) relative to n for the motion direction at angle ψ from n.
namespace {
// The support the ICR sits on (to rounding), or −1.
int pivotSupport(const FrictionModel& fm, Vec2 c, Vec2 m, double omega) {
  for (size_t i = 0; i < fm.points.size(); ++i)
    if (len(m + omega * perpLeft(fm.points[i] - c)) < 1e-7) return static_cast<int>(i);
  return -1;
}
// The balance when the object pivots about support `k` with the motion (m, ω) of the contact point:
// the other supports' friction forces f_j = −a_j v_j / |v_j|, the external wrench, and the unknown
// contact force λ d plus the pivot's own force f_k, with the moments about c (d passes through c).
// Returns (λ, f_kx, f_ky), or nothing when another support does not move (its force is undefined).
std::optional<Eigen::Vector3d> pivotBalance(const FrictionModel& fm, Vec2 c, Vec2 m, double omega, int k, Vec2 d,
                                            const Wrench& ext) {
  Vec2 f{};
  double mc = ext.moment - cross(c, ext.force);
  for (size_t j = 0; j < fm.points.size(); ++j) {
    if (static_cast<int>(j) == k) continue;
    const Vec2 r = fm.points[j] - c;
    const Vec2 v = m + omega * perpLeft(r);
    const double speed = len(v);
    if (speed < 1e-12) return std::nullopt;
    const Vec2 fj = (-fm.a[j] / speed) * v;
    f += fj;
    mc += cross(r, fj);
  }
  f += ext.force;
  // Unknowns λ, fkx, fky: λ d + fk = −f ;  rk × fk = −mc.
  const Vec2 rk = fm.points[k] - c;
  Eigen::Matrix3d A;
  A << d.x, 1, 0, d.y, 0, 1, 0, -rk.y, rk.x;
  return Eigen::Vector3d(A.colPivHouseholderQr().solve(Eigen::Vector3d(-f.x, -f.y, -mc)));
}

// Contact force λ d when the object pivots about support `k`.
Vec2 pivotForce(const FrictionModel& fm, Vec2 c, Vec2 m, double omega, int k, Vec2 d, const Wrench& ext) {
  auto x = pivotBalance(fm, c, m, omega, k, d, ext);
  return x ? (*x)(0) * d : Vec2{};
}

// Sliding with the object pivoting about support k (the ICR on it): the rotation about p_k with
// v_c · d = 1 is the motion when the balancing force at p_k fits within its friction disc and the
// contact force along d pushes (λ > 0).
bool pivotSlide(const FrictionModel& fm, Vec2 c, Vec2 n, Vec2 d, const Wrench& ext, int k, Vec2* vc, double* omega) {
  const Vec2 jr = perpLeft(c - fm.points[k]);  // v_c = ω J (c − p_k)
  const double jd = dot(jr, d);
  if (std::abs(jd) < 1e-12 * fm.size) return false;
  const double w = 1.0 / jd;
  const Vec2 v = w * jr;
  if (dot(v, n) <= 0) return false;
  auto x = pivotBalance(fm, c, v, w, k, d, ext);
  if (!x || !((*x)(0) > 0) || std::sqrt((*x)(1) * (*x)(1) + (*x)(2) * (*x)(2)) > fm.a[k] * (1 + 1e-9)) return false;
  *vc = v;
  *omega = w;
  return true;
}
struct GammaFn {
  const FrictionModel& fm;
  Vec2 c, n, t;
  const Wrench& ext;
  double beta = NAN;  // warm start carried between evaluations
  double eval(double psi, MotionSolve* ms_out = nullptr) {
    const Vec2 m = std::cos(psi) * n + std::sin(psi) * t;
    MotionSolve ms = solveMotion(fm, c, m, ext, beta);
    beta = ms.beta;
    if (ms_out) *ms_out = ms;
    return std::atan2(dot(ms.force, t), dot(ms.force, n));
  }
};

// ψ in [lo, hi] with γ(ψ) = target (γ increasing); clamps at the ends when out of range.
double solvePsi(GammaFn& g, double target, double lo, double hi, double guess) {
  auto G = [&](double psi) { return g.eval(psi) - target; };
  if (std::isfinite(guess) && guess > lo && guess < hi) {
    // Narrow the bracket round the warm start first.
    double d = 1e-4;
    for (int k = 0; k < 6; ++k, d *= 16) {
      const double a = std::max(lo, guess - d), b = std::min(hi, guess + d);
      const double ga = G(a), gb = G(b);
      if (ga <= 0 && gb >= 0) {
        if (ga == 0) return a;
        if (gb == 0) return b;
        std::uintmax_t it = 100;
        auto r = boost::math::tools::toms748_solve(G, a, b, ga, gb, AngleTol{1e-14}, it);
        return 0.5 * (r.first + r.second);
      }
      if (a == lo && b == hi) break;
    }
  }
  const double glo = G(lo), ghi = G(hi);
  if (glo >= 0) return lo;
  if (ghi <= 0) return hi;
  std::uintmax_t it = 100;
  auto r = boost::math::tools::toms748_solve(G, lo, hi, glo, ghi, AngleTol{1e-14}, it);
  return 0.5 * (r.first + r.second);
}
} // namespace

namespace {
// The sliding solution with the contact force on the cone edge of `side`. `fast_only`: only the
// warm-started paths (pivot, Newton); false when they do not apply.
bool slideSolution(const FrictionModel& fm, Vec2 c, Vec2 n, Vec2 u, double mu_c, const Wrench& ext,
                   const ContactSolution* guess, int side, double stick_beta, double stick_omega, bool fast_only,
                   ContactSolution* out) {
  ContactSolution& s = *out;
  const Vec2 t{n.y, -n.x};
  const double alpha = std::atan(mu_c);
  const double un = dot(u, n);
  struct {
    double beta, omega;
  } st{stick_beta, stick_omega};
  const Vec2 d = std::cos(alpha) * n + (side * std::sin(alpha)) * t;
  const Vec2 e = perpLeft(d);
  // Fast path: Newton on the balance from the previous sliding twist (or the sticking one).
  double ws, ww;
  if (guess && guess->kind == ContactKind::Slide && guess->side == side && std::isfinite(guess->slide_s)) {
    ws = guess->slide_s, ww = guess->slide_w;
  } else {
    const double ud = dot(u, d);
    ws = dot(u, e) / ud;
    ww = st.omega * fm.size / ud;
  }
  double psi = NAN;
  MotionSolve ms;
  Vec2 m;
  int pivot = -1;
  auto tryPivot = [&](int k) {
    Vec2 vc;
    double w;
    if (!pivotSlide(fm, c, n, d, ext, k, &vc, &w)) return false;
    const double lv = len(vc);
    m = (1.0 / lv) * vc;
    psi = std::atan2(dot(m, t), dot(m, n));
    ms.omega = w / lv;
    ms.beta = std::atan(ms.omega * fm.size);
    pivot = k;
    return true;
  };
  const bool same_side = guess && guess->kind == ContactKind::Slide && guess->side == side;
  if (same_side && guess->pivot >= 0 && tryPivot(guess->pivot)) {
    // still pivoting about the same support
  } else if (slideNewton(fm, c, d, ext, &ws, &ww)) {
    const Vec2 vc = d + ws * e;
    if (dot(vc, n) > 0 && pivotSupport(fm, c, unitOf(vc), ww / fm.size / len(vc)) < 0) {
      m = unitOf(vc);
      psi = std::atan2(dot(m, t), dot(m, n));
      ms.omega = ww / fm.size / len(vc);
      ms.beta = std::atan(ms.omega * fm.size);
      ms.force = frictionForce(fm, c, m, ms.beta) - ext.force;
    }
  }
  if (std::isnan(psi) && fast_only) return false;
  if (std::isnan(psi)) {
    for (size_t k = 0; k < fm.points.size() && std::isnan(psi); ++k) tryPivot(static_cast<int>(k));
  }
  if (std::isnan(psi)) {
    // Exact: the ray of motion ψ whose friction force has the cone edge's angle (γ(ψ) increasing),
    // by bisection (TOMS 748) on the remaining range.
    const double psi_u = std::atan2(dot(u, t), un);
    const double edge = 1e-9;
    GammaFn g{fm, c, n, t, ext, guess ? guess->beta : st.beta};
    const double psi_guess = (guess && guess->kind == ContactKind::Slide && guess->side == side) ? guess->psi : NAN;
    psi = side > 0 ? solvePsi(g, side * alpha, -kHalfPi + edge, psi_u, psi_guess)
                   : solvePsi(g, side * alpha, psi_u, kHalfPi - edge, psi_guess);
    g.eval(psi, &ms);
    m = std::cos(psi) * n + std::sin(psi) * t;
    ws = dot(m, e) / dot(m, d);
    ww = ms.omega * fm.size / dot(m, d);
  }
  const double k = un / dot(m, n);
  s.kind = ContactKind::Slide;
  s.side = side;
  s.vc = k * m;
  s.omega = k * ms.omega;
  s.force = ms.force;
  s.slide_s = dot(m, e) / dot(m, d);
  s.slide_w = ms.omega * fm.size / dot(m, d);
  s.pivot = pivot;
  // With the ICR on a support point (the object pivots about it) that support's friction is any force
  // within its disc: the contact force then follows from the balance with the force on the cone edge.
  if (pivot < 0) pivot = pivotSupport(fm, c, m, ms.omega);
  if (pivot >= 0) s.force = pivotForce(fm, c, m, ms.omega, pivot, d, ext);
  else s.force = ms.force;
  s.slip = dot(s.vc - u, t);
  s.beta = ms.beta;
  s.psi = psi;
  return true;
}
} // namespace

ContactSolution solveFaceContact(const FrictionModel& fm, Vec2 c, Vec2 n, Vec2 u, double mu_c, const Wrench& ext,
                                 const ContactSolution* guess) {
  ContactSolution s;
  const double sp = len(u);
  const double un = dot(u, n);
  if (sp <= 0 || un <= 1e-12 * sp) return s;  // the pusher moves away from (or along) the face
  const Vec2 t{n.y, -n.x};                     // n = J t
  const double alpha = std::atan(mu_c);
  // Still sliding? A sliding solution whose slip opposes its friction force is the solution (the
  // quasi-static problem has one), so the sticking trial can be skipped.
  if (guess && guess->kind == ContactKind::Slide && std::isfinite(guess->slide_s) &&
      slideSolution(fm, c, n, u, mu_c, ext, guess, guess->side, guess->beta, NAN, true, &s) &&
      s.slip * s.side < -1e-9 * sp)
    return s;
  s = {};
  const ContactSolution st = solveStick(fm, c, u, ext, guess);
  const double ang = std::atan2(dot(st.force, t), dot(st.force, n));
  if (std::abs(ang) <= alpha + 1e-9) return st;
  // Sliding: the force lies on the cone edge on the side the sticking force leaves it; find the
  // ray of motion ψ whose friction force has that angle (γ(ψ) is increasing).
  slideSolution(fm, c, n, u, mu_c, ext, guess, ang > 0 ? 1 : -1, st.beta, st.omega, false, &s);
  return s;
}

std::vector<std::vector<IcrLocusPoint>> icrLociChains(const FrictionModel& fm, Vec2 c, Vec2 n, double mu_c, int samples) {
  const Vec2 t{n.y, -n.x};
  const double alpha = std::atan(mu_c);
  std::vector<std::vector<IcrLocusPoint>> chains;
  Wrench none;
  GammaFn g{fm, c, n, t, none};
  int last_sense = 2;
  bool open = false;
  for (int k = 0; k < samples; ++k) {
    const double psi = -kHalfPi + kPi * (k + 0.5) / samples;
    MotionSolve ms;
    IcrLocusPoint p;
    p.psi = psi;
    p.gamma = g.eval(psi, &ms);
    const Vec2 m = std::cos(psi) * n + std::sin(psi) * t;
    p.translation = !icrOf(c, m, ms.omega, &p.icr);
    const int sense = p.translation ? 0 : (ms.omega > 0 ? 1 : -1);
    if (sense != last_sense) open = false;  // the ICR passes through infinity: a new chain
    last_sense = sense;
    if (std::abs(p.gamma) <= alpha) {
      if (!open) chains.emplace_back();
      chains.back().push_back(p);
      open = true;
    } else {
      open = false;
    }
  }
  return chains;
}

void motionCone(const FrictionModel& fm, Vec2 c, Vec2 n, double mu_c, const Wrench& ext, double* psi_lo, double* psi_hi) {
  const Vec2 t{n.y, -n.x};
  const double alpha = std::atan(mu_c);
  GammaFn g{fm, c, n, t, ext};
  *psi_lo = solvePsi(g, -alpha, -kHalfPi + 1e-9, kHalfPi - 1e-9, NAN);
  *psi_hi = solvePsi(g, alpha, -kHalfPi + 1e-9, kHalfPi - 1e-9, NAN);
}

} // namespace lcnp
