#include "core/geom/trace.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace lcnp {

double moveAngle(Vec2 d) { return wrapTwoPi(std::atan2(d.y, d.x)); }

namespace {

// Drops repeated consecutive vertices (and a closing repeat of the first).
Loop cleanLoop(const Loop& in) {
  Loop out;
  out.reserve(in.size());
  for (Vec2 v : in)
    if (out.empty() || !(out.back() == v)) out.push_back(v);
  while (out.size() > 1 && out.front() == out.back()) out.pop_back();
  return out;
}

Turn makeTurn(Vec2 p, Vec2 din, Vec2 dout) {
  Turn t;
  t.p = p;
  t.din = din;
  t.dout = dout;
  t.alpha = moveAngle(din);
  t.beta = moveAngle(dout);
  double c = cross(din, dout);
  t.convex = c > 0 || (c == 0 && dot(din, dout) >= 0);
  return t;
}

// Appends the closed cycle through pts (edge i from pts[i] to pts[i+1]) to t.
void appendCycle(Trace& t, const Loop& pts, const std::vector<bool>* inner) {
  const size_t n = pts.size();
  if (n < 2) return;
  t.cycles.push_back(int(t.moves.size()));
  for (size_t i = 0; i < n; ++i) {
    Move m;
    m.p = pts[i];
    m.d = pts[(i + 1) % n] - pts[i];
    m.inner = inner ? (*inner)[i] : false;
    t.moves.push_back(m);
  }
  for (size_t i = 0; i < n; ++i) {
    Vec2 din = pts[i] - pts[(i + n - 1) % n], dout = pts[(i + 1) % n] - pts[i];
    t.turns.push_back(makeTurn(pts[i], din, dout));
  }
}

// Is direction d strictly inside the interior wedge at vertex v (prev u, next w; interior on the left)?
bool inWedge(Vec2 u, Vec2 v, Vec2 w, Vec2 d) {
  double a = std::atan2((w - v).y, (w - v).x);
  double b = std::atan2((u - v).y, (u - v).x);
  double g = std::atan2(d.y, d.x);
  double span = wrapTwoPi(b - a), off = wrapTwoPi(g - a);
  if (span == 0) span = kTwoPi;
  return off > 0 && off < span;
}

bool segmentBlocked(Vec2 h, Vec2 v, const Loop& loop) {
  const size_t n = loop.size();
  Vec2 s = v - h;
  for (size_t i = 0; i < n; ++i) {
    Vec2 p = loop[i], q = loop[(i + 1) % n];
    bool ph = p == h || p == v, qh = q == h || q == v;
    if (ph && qh) return true;  // the candidate is an existing edge
    if (ph || qh) {
      // Shares an endpoint: blocked only if the edge runs along the candidate.
      Vec2 shared = ph ? p : q, other = ph ? q : p;
      Vec2 e = other - shared, dirFromShared = shared == h ? s : -s;
      if (cross(e, dirFromShared) == 0 && dot(e, dirFromShared) > 0) return true;
      continue;
    }
    if (segmentsIntersect(h, v, p, q)) return true;
  }
  return false;
}

}  // namespace

Trace loopTraces(const Polygon& polyIn) {
  Polygon poly = polyIn;
  normalizeOrientation(poly);
  Trace t;
  appendCycle(t, cleanLoop(poly.outer), nullptr);
  for (const Loop& h : poly.holes) appendCycle(t, cleanLoop(h), nullptr);
  return t;
}

Trace traceOf(const Polygon& polyIn) {
  Polygon poly = polyIn;
  normalizeOrientation(poly);
  Loop loop = cleanLoop(poly.outer);
  if (loop.size() < 3) throw std::invalid_argument("traceOf: a polygon needs at least 3 distinct vertices");
  std::vector<bool> inner(loop.size(), false);
  std::vector<Loop> holes;
  for (const Loop& h : poly.holes) {
    Loop c = cleanLoop(h);
    if (c.size() >= 3) holes.push_back(std::move(c));
  }
  // Join the holes one at a time, each by the shortest inner edge from one of its vertices to a
  // vertex of the loop built so far that crosses no edge of any loop and enters the interior at both
  // ends (a hole hidden behind others waits until one of those has been joined).
  std::vector<bool> joined(holes.size(), false);
  for (size_t round = 0; round < holes.size(); ++round) {
    double best = std::numeric_limits<double>::infinity();
    size_t bestHole = 0, bestH = 0, bestL = 0;
    const size_t nl = loop.size();
    for (size_t hi = 0; hi < holes.size(); ++hi) {
      if (joined[hi]) continue;
      const Loop& hole = holes[hi];
      const size_t nh = hole.size();
      for (size_t a = 0; a < nh; ++a) {
        Vec2 h = hole[a];
        for (size_t b = 0; b < nl; ++b) {
          Vec2 v = loop[b];
          double len = norm2(v - h);
          if (len == 0 || len >= best) continue;
          if (!inWedge(hole[(a + nh - 1) % nh], h, hole[(a + 1) % nh], v - h)) continue;
          if (!inWedge(loop[(b + nl - 1) % nl], v, loop[(b + 1) % nl], h - v)) continue;
          bool blocked = segmentBlocked(h, v, loop);
          for (size_t o = 0; o < holes.size() && !blocked; ++o)
            if (!joined[o]) blocked = segmentBlocked(h, v, holes[o]);
          if (blocked) continue;
          best = len;
          bestHole = hi;
          bestH = a;
          bestL = b;
        }
      }
    }
    if (!std::isfinite(best)) throw std::invalid_argument("traceOf: a hole cannot be joined to the outer loop (loops cross?)");
    joined[bestHole] = true;
    const Loop& hole = holes[bestHole];
    const size_t nh = hole.size();
    // loop[0..bestL], hole[bestH..], hole[..bestH], loop[bestL..]
    Loop merged;
    std::vector<bool> mi;
    merged.reserve(nl + nh + 2);
    for (size_t b = 0; b <= bestL; ++b) {
      merged.push_back(loop[b]);
      mi.push_back(b == bestL ? true : inner[b]);
    }
    for (size_t s = 0; s <= nh; ++s) {
      merged.push_back(hole[(bestH + s) % nh]);
      mi.push_back(s == nh);  // the last hole vertex (a repeat of the first) leaves by the inner edge
    }
    for (size_t b = bestL; b < nl; ++b) {
      merged.push_back(loop[b]);
      mi.push_back(inner[b]);
    }
    loop = std::move(merged);
    inner = std::move(mi);
  }
  Trace t;
  appendCycle(t, loop, &inner);
  return t;
}

Trace rotatedTrace(const Trace& in, double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  Trace t = in;
  for (Move& m : t.moves) {
    m.p = rotate(m.p, c, s);
    m.d = rotate(m.d, c, s);
  }
  for (Turn& u : t.turns) {
    u.p = rotate(u.p, c, s);
    u.din = rotate(u.din, c, s);
    u.dout = rotate(u.dout, c, s);
    u.alpha = wrapTwoPi(u.alpha + theta);
    u.beta = wrapTwoPi(u.beta + theta);
  }
  return t;
}

Trace negatedTrace(const Polygon& objectLocal, double theta) {
  return rotatedTrace(traceOf(negated(objectLocal)), theta);
}

namespace {

// Does move direction d lie in the range turn t sweeps? The range runs counter-clockwise from `s` to
// `e`: (din → dout) for a convex turn, (dout → din) for a concave one (its headlights sweep clockwise).
// Spans are below π, so two cross products decide. Ties follow the perturbation of the second trace
// by +ε: a move of the first trace against a turn of the second is valid on (s, e], a turn of the
// first against a move of the second on [s, e).
inline bool validPair(const Turn& t, Vec2 d, bool moveOfFirst) {
  Vec2 s = t.convex ? t.din : t.dout, e = t.convex ? t.dout : t.din;
  double cs = cross(s, d), ce = cross(d, e);
  if (moveOfFirst) return cs > 0 && (ce > 0 || (ce == 0 && dot(d, e) > 0));
  return (cs > 0 || (cs == 0 && dot(s, d) > 0)) && ce > 0;
}

inline void emit(std::vector<Move>& out, Vec2 base, const Move& m, bool convex) {
  if (convex) out.push_back(Move{base + m.p, m.d, m.inner});
  else out.push_back(Move{base + m.p + m.d, -m.d, m.inner});
}

}  // namespace

void convolveMovesInto(const Trace& a, const Trace& b, std::vector<Move>& out) {
  for (const Move& m : a.moves)
    for (const Turn& t : b.turns)
      if (validPair(t, m.d, true)) emit(out, t.p, m, t.convex);
  for (const Turn& t : a.turns)
    for (const Move& m : b.moves)
      if (validPair(t, m.d, false)) emit(out, t.p, m, t.convex);
}

std::vector<Move> convolveMoves(const Trace& a, const Trace& b) {
  std::vector<Move> out;
  out.reserve(a.moves.size() + b.moves.size() + 8);
  convolveMovesInto(a, b, out);
  return out;
}

Trace orderIntoTrace(std::vector<Move> moves) {
  double scale = 0;
  for (const Move& m : moves)
    scale = std::max({scale, std::abs(m.p.x), std::abs(m.p.y), std::abs(m.p.x + m.d.x), std::abs(m.p.y + m.d.y)});
  const double tol = 1e-9 * (scale + 1e-300);
  moves.erase(std::remove_if(moves.begin(), moves.end(), [&](const Move& m) { return norm(m.d) <= tol; }), moves.end());
  const size_t n = moves.size();
  Trace t;
  if (n == 0) return t;
  // Cluster the start points into vertices (sorted by x, merged within tol), then map each end.
  std::vector<size_t> order(n);
  for (size_t i = 0; i < n; ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t i, size_t j) { return moves[i].p.x < moves[j].p.x; });
  std::vector<int> startV(n, -1);
  std::vector<Vec2> vpos;
  for (size_t oi = 0; oi < n; ++oi) {
    size_t i = order[oi];
    if (startV[i] >= 0) continue;
    int id = int(vpos.size());
    vpos.push_back(moves[i].p);
    for (size_t oj = oi; oj < n && moves[order[oj]].p.x - moves[i].p.x <= tol; ++oj) {
      size_t j = order[oj];
      if (startV[j] < 0 && norm(moves[j].p - moves[i].p) <= tol) startV[j] = id;
    }
  }
  std::vector<double> xs(n);
  for (size_t oi = 0; oi < n; ++oi) xs[oi] = moves[order[oi]].p.x;
  std::vector<int> endV(n, -1);
  for (size_t i = 0; i < n; ++i) {
    Vec2 e = moves[i].p + moves[i].d;
    auto it = std::lower_bound(xs.begin(), xs.end(), e.x - tol);
    double bestD = tol;
    for (size_t oj = size_t(it - xs.begin()); oj < n && xs[oj] <= e.x + tol; ++oj) {
      double dd = norm(moves[order[oj]].p - e);
      if (dd <= bestD) {
        bestD = dd;
        endV[i] = startV[order[oj]];
      }
    }
    if (endV[i] < 0) throw std::invalid_argument("orderIntoTrace: the moves do not close (a move ends where none starts)");
  }
  // Degrees must balance for closed cycles; then Hierholzer's algorithm gives one circuit per component.
  const size_t nv = vpos.size();
  std::vector<int> outdeg(nv, 0), indeg(nv, 0);
  for (size_t i = 0; i < n; ++i) {
    ++outdeg[startV[i]];
    ++indeg[endV[i]];
  }
  for (size_t v = 0; v < nv; ++v)
    if (outdeg[v] != indeg[v]) throw std::invalid_argument("orderIntoTrace: the moves do not close (unbalanced vertex)");
  std::vector<std::vector<int>> outEdges(nv);
  for (size_t i = 0; i < n; ++i) outEdges[startV[i]].push_back(int(i));
  std::vector<size_t> next(nv, 0);
  std::vector<bool> used(n, false);
  for (size_t s = 0; s < n; ++s) {
    if (used[s]) continue;
    // Iterative Hierholzer from the start vertex of move s.
    std::vector<int> stackE, circuit;
    int v = startV[s];
    std::vector<int> stackV{v};
    while (!stackV.empty()) {
      int u = stackV.back();
      while (next[u] < outEdges[u].size() && used[outEdges[u][next[u]]]) ++next[u];
      if (next[u] < outEdges[u].size()) {
        int e = outEdges[u][next[u]++];
        used[e] = true;
        stackE.push_back(e);
        stackV.push_back(endV[e]);
      } else {
        stackV.pop_back();
        if (!stackE.empty()) {
          circuit.push_back(stackE.back());
          stackE.pop_back();
        }
      }
    }
    std::reverse(circuit.begin(), circuit.end());
    if (circuit.empty()) continue;
    const size_t base = t.moves.size();
    t.cycles.push_back(int(base));
    for (int e : circuit) {
      Move m = moves[e];
      m.p = vpos[startV[e]];
      t.moves.push_back(m);
    }
    const size_t cn = circuit.size();
    for (size_t k = 0; k < cn; ++k) {
      const Move& prev = t.moves[base + (k + cn - 1) % cn];
      const Move& cur = t.moves[base + k];
      t.turns.push_back(makeTurn(cur.p, prev.d, cur.d));
    }
  }
  return t;
}

int windingNumber(const std::vector<Move>& moves, Vec2 p) {
  int w = 0;
  for (const Move& m : moves) {
    Vec2 a = m.p, b = m.p + m.d;
    if (a.y <= p.y) {
      if (b.y > p.y && cross(b - a, p - a) > 0) ++w;
    } else if (b.y <= p.y && cross(b - a, p - a) < 0) {
      --w;
    }
  }
  return w;
}

std::vector<Segment> segmentsOf(const std::vector<Move>& moves) {
  std::vector<Segment> s;
  s.reserve(moves.size());
  for (const Move& m : moves) s.push_back({m.p, m.p + m.d});
  return s;
}

}  // namespace lcnp
