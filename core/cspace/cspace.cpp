#include "core/cspace/cspace.h"

#include "core/cspace/raster.h"
#include "core/util/error.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace lcnp {

std::vector<Segment> cobstacleBoundary(const Polygon& objectLocal, const Polygon& obstacle, double theta) {
  return segmentsOf(convolveMoves(traceOf(obstacle), negatedTrace(objectLocal, theta)));
}

namespace {

struct ObstacleData {
  Trace trace;
  Box2 box;
};

// out = in turned by (c, s); out already has in's shape, so nothing is allocated.
void rotateInto(const Trace& in, double c, double s, Trace& out) {
  for (size_t i = 0; i < in.moves.size(); ++i) {
    out.moves[i].p = rotate(in.moves[i].p, c, s);
    out.moves[i].d = rotate(in.moves[i].d, c, s);
  }
  for (size_t i = 0; i < in.turns.size(); ++i) {
    out.turns[i].p = rotate(in.turns[i].p, c, s);
    out.turns[i].din = rotate(in.turns[i].din, c, s);
    out.turns[i].dout = rotate(in.turns[i].dout, c, s);
  }
}

}  // namespace

OccupancyGrid buildOccupancy(const Polygon& objectLocal, const std::vector<Polygon>& obstacles, const GridSpec& spec,
                             const std::function<void(int, int)>& progress, const CancelToken& cancel) {
  // Refused before allocating: a grid too large for the machine is bad input, not a crash.
  if (auto why = gridSizeProblem(spec.nx, spec.ny, spec.nt)) throw InputError("", "/grid", *why);
  if (!(spec.workspace.xmax > spec.workspace.xmin && spec.workspace.ymax > spec.workspace.ymin))
    throw std::invalid_argument("buildOccupancy: empty workspace");
  OccupancyGrid grid(spec);
  const Trace objBase = traceOf(negated(objectLocal));  // the angles are not used on the hot path
  Trace obj = objBase;
  std::vector<ObstacleData> obs;
  obs.reserve(obstacles.size());
  for (const Polygon& p : obstacles) obs.push_back({traceOf(p), bounds(p)});

  SliceRaster raster(spec);
  std::vector<Move> moves;
  moves.reserve(256);
  const int nt = spec.nt;
  for (int k = 0; k < nt; ++k) {
    cancel.throwIfCancelled();
    if (progress) progress(k, nt);
    const double th = k * spec.dtheta();
    rotateInto(objBase, std::cos(th), std::sin(th), obj);
    // Extent of −M_θ (so M_θ spans [−max, −min]).
    Box2 nb{1e300, 1e300, -1e300, -1e300};
    for (const Move& m : obj.moves) {
      nb.xmin = std::min(nb.xmin, m.p.x);
      nb.xmax = std::max(nb.xmax, m.p.x);
      nb.ymin = std::min(nb.ymin, m.p.y);
      nb.ymax = std::max(nb.ymax, m.p.y);
    }
    uint8_t* slice = grid.slice(k);
    // The object stays on the table: its reference point must lie in the eroded rectangle.
    const Box2& W = spec.workspace;
    Box2 free{W.xmin + nb.xmax, W.ymin + nb.ymax, W.xmax + nb.xmin, W.ymax + nb.ymin};
    CellRange fr = raster.cellsInside(free);
    raster.markOutside(slice, fr);
    if (fr.empty()) continue;
    for (const ObstacleData& o : obs) {
      Box2 cb{o.box.xmin + nb.xmin, o.box.ymin + nb.ymin, o.box.xmax + nb.xmax, o.box.ymax + nb.ymax};
      CellRange r = raster.cellsTouching(cb).intersect(fr);
      if (r.empty()) continue;  // bounding-box culling
      moves.clear();
      convolveMovesInto(o.trace, obj, moves);
      raster.fillRegion(slice, r, moves);
    }
  }
  if (progress) progress(nt, nt);
  return grid;
}

std::vector<Facet> computeFacets(const Polygon& objectLocal, const std::vector<Polygon>& obstacles) {
  const Trace objT = loopTraces(negated(objectLocal));
  std::vector<Facet> facets;
  for (size_t oi = 0; oi < obstacles.size(); ++oi) {
    const Trace obT = loopTraces(obstacles[oi]);
    // Object edge e (direction γ_e + θ) against obstacle vertex v: valid while γ_e + θ is in the sweep.
    for (size_t e = 0; e < objT.moves.size(); ++e) {
      double g = moveAngle(objT.moves[e].d);
      for (size_t v = 0; v < obT.turns.size(); ++v) {
        const Turn& t = obT.turns[v];
        double s = t.convex ? t.alpha : t.beta, span = wrapTwoPi(t.convex ? t.beta - t.alpha : t.alpha - t.beta);
        if (span <= 0 || span >= kPi) continue;  // straight vertex: no contact surface
        double t0 = wrapTwoPi(s - g);
        facets.push_back({int(oi), true, int(e), int(v), t0, t0 + span});
      }
    }
    // Obstacle edge (fixed direction γ) against object vertex v (sweep turned by θ).
    for (size_t e = 0; e < obT.moves.size(); ++e) {
      double g = moveAngle(obT.moves[e].d);
      for (size_t v = 0; v < objT.turns.size(); ++v) {
        const Turn& t = objT.turns[v];
        double s = t.convex ? t.alpha : t.beta, span = wrapTwoPi(t.convex ? t.beta - t.alpha : t.alpha - t.beta);
        if (span <= 0 || span >= kPi) continue;
        // g ∈ [s + θ, s + θ + span]  ⇔  θ ∈ [g − s − span, g − s]
        double t0 = wrapTwoPi(g - s - span);
        facets.push_back({int(oi), false, int(e), int(v), t0, t0 + span});
      }
    }
  }
  return facets;
}

Segment facetSegment(const Polygon& objectLocal, const std::vector<Polygon>& obstacles, const Facet& f, double theta) {
  const Trace objT = rotatedTrace(loopTraces(negated(objectLocal)), theta);
  const Trace obT = loopTraces(obstacles.at(size_t(f.obstacle)));
  const Move& m = f.object_edge ? objT.moves.at(size_t(f.edge)) : obT.moves.at(size_t(f.edge));
  const Turn& t = f.object_edge ? obT.turns.at(size_t(f.vertex)) : objT.turns.at(size_t(f.vertex));
  Vec2 a = t.p + m.p, b = a + m.d;
  return t.convex ? Segment{a, b} : Segment{b, a};
}

FacetMesh facetMesh(const Polygon& objectLocal, const std::vector<Polygon>& obstacles, const std::vector<Facet>& facets,
                    double max_step) {
  FacetMesh mesh;
  mesh.facet_count = facets.size();
  if (!(max_step > 0)) max_step = 0.05;
  const Trace objBase = loopTraces(negated(objectLocal));
  std::vector<Trace> obT;
  for (const Polygon& p : obstacles) obT.push_back(loopTraces(p));
  auto strip = [&](const Facet& f, double a0, double a1, double offset) {
    int steps = std::max(1, int(std::ceil((a1 - a0) / max_step)));
    int first = int(mesh.vertices.size());
    for (int s = 0; s <= steps; ++s) {
      double th = a0 + (a1 - a0) * s / steps;
      double c = std::cos(th), sn = std::sin(th);
      Vec2 a, d;
      if (f.object_edge) {
        const Move& m = objBase.moves[size_t(f.edge)];
        a = obT[size_t(f.obstacle)].turns[size_t(f.vertex)].p + rotate(m.p, c, sn);
        d = rotate(m.d, c, sn);
      } else {
        const Move& m = obT[size_t(f.obstacle)].moves[size_t(f.edge)];
        a = m.p + rotate(objBase.turns[size_t(f.vertex)].p, c, sn);
        d = m.d;
      }
      Vec2 b = a + d;
      mesh.vertices.push_back({a.x, a.y, th - offset});
      mesh.vertices.push_back({b.x, b.y, th - offset});
    }
    for (int s = 0; s < steps; ++s) {
      int v = first + 2 * s;
      mesh.triangles.push_back({v, v + 1, v + 3});
      mesh.triangles.push_back({v, v + 3, v + 2});
    }
  };
  for (const Facet& f : facets) {
    if (f.theta1 <= kTwoPi) {
      strip(f, f.theta0, f.theta1, 0);
    } else {  // wraps past 2π: two strips so every vertex has θ in [0, 2π]
      strip(f, f.theta0, kTwoPi, 0);
      strip(f, kTwoPi, f.theta1, kTwoPi);
    }
  }
  return mesh;
}

std::vector<int> missedFacets(const std::vector<Facet>& facets, int nt) {
  std::vector<int> missed;
  const double dth = kTwoPi / nt;
  for (size_t i = 0; i < facets.size(); ++i) {
    const Facet& f = facets[i];
    double k = std::ceil(f.theta0 / dth - 1e-9);
    if (k * dth > f.theta1 + 1e-12) missed.push_back(int(i));
  }
  return missed;
}

CSpaceBuild buildCSpace(const Polygon& objectLocal, const std::vector<Polygon>& obstacles, const GridSpec& spec,
                        bool with_facets, const std::function<void(int, int)>& progress, const CancelToken& cancel) {
  CSpaceBuild b;
  auto t0 = std::chrono::steady_clock::now();
  b.grid = buildOccupancy(objectLocal, obstacles, spec, progress, cancel);
  b.build_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (with_facets) {
    cancel.throwIfCancelled();
    b.facets = computeFacets(objectLocal, obstacles);
    b.mesh = facetMesh(objectLocal, obstacles, b.facets);
    b.missed_facets = missedFacets(b.facets, spec.nt);
  }
  return b;
}

}  // namespace lcnp
