#pragma once
// The trace representation of §4.2.4 (after Guibas, Ramshaw and Stolfi 1983): a closed tracing of a
// polygon as turns (the headlight sweep at a vertex) and moves (the motion along an edge), and the
// trace convolution that gives the boundary of a Minkowski sum, i.e. of a C-space obstacle.
#include "core/geom/polygon.h"

#include <vector>

namespace lcnp {

struct Segment {
  Vec2 a, b;
};

/// Turn at vertex p from the incoming move angle alpha to the outgoing move angle beta (both in
/// [0, 2π)). A convex turn sweeps counter-clockwise (left, < π); a concave one sweeps clockwise.
struct Turn {
  Vec2 p;
  double alpha = 0, beta = 0;
  bool convex = true;
  Vec2 din, dout;  // incoming and outgoing move vectors (the validity test uses them, not the angles)
};

/// Move from p to p + d. `inner` marks the inner edges that join a hole to the outer loop: they are
/// part of the tracing (so the convolution stays one closed cycle) but are not contact surfaces.
struct Move {
  Vec2 p;
  Vec2 d;
  bool inner = false;
};

/// turns[i] is the turn at moves[i].p (from the previous move of its cycle to moves[i]).
/// A trace may hold several closed cycles: cycles[c] is the index of the first move of cycle c
/// (a non-empty trace always has cycles[0] == 0); cycle c ends where cycle c+1 starts.
struct Trace {
  std::vector<Turn> turns;
  std::vector<Move> moves;
  std::vector<int> cycles;
};

/// Move angle γ = atan2(dy, dx) in [0, 2π).
double moveAngle(Vec2 d);

/// Trace of a polygon (outer CCW, holes CW; the orientation is normalized here). Holes are joined to
/// the outer loop by inner edges (each traversed once each way), so the trace is one closed cycle.
Trace traceOf(const Polygon& poly);
/// The same trace turned by theta about the origin (angles shifted, points rotated).
Trace rotatedTrace(const Trace& t, double theta);
/// Each loop of the polygon as its own closed cycle, without inner edges (used for facets).
/// Vertex indices: the outer loop's, then each hole's in order (after normalizeOrientation).
Trace loopTraces(const Polygon& poly);
/// Trace_θ(−M): the trace of the negated moving polygon at orientation theta (object frame, origin
/// at the reference point).
Trace negatedTrace(const Polygon& objectLocal, double theta);

/// Convolution (eq. 4.20): the unordered move–turn and turn–move pairs that pass the validity test
/// (the move angle within the range the turn's headlights sweep). A convex turn adds the move at
/// P_i + P_j; a concave turn adds it reversed, from P_i + P_j + d. Ties between parallel edges are
/// broken as if b were turned by an infinitesimal positive angle, so each boundary piece is counted
/// once. The region of non-zero winding number of the result is the Minkowski sum a ⊕ b.
std::vector<Move> convolveMoves(const Trace& a, const Trace& b);
/// Same, appending to `out` without clearing it (no allocation once `out` has grown): the hot path.
void convolveMovesInto(const Trace& a, const Trace& b, std::vector<Move>& out);

/// Orders moves into closed cycles (each move starting where the previous one ends, matched within
/// a tolerance relative to the coordinates) and inserts the turns, so the result can be convolved
/// again. Zero-length moves are dropped. Throws std::invalid_argument when the moves do not close.
Trace orderIntoTrace(std::vector<Move> moves);

/// Winding number of the closed moves around p (p should not lie on a move).
int windingNumber(const std::vector<Move>& moves, Vec2 p);
/// Segments of the moves (table frame when the traces were).
std::vector<Segment> segmentsOf(const std::vector<Move>& moves);

} // namespace lcnp
