#pragma once
// The remedy of §3.4 (Figs. 3-12, 3-13): intermediate points on the nominal path. A waypoint far
// ahead leaves the trajectory controller one target for a long stretch, where the min-norm
// controller can stall against a wall (Fig. 3-12: "if we introduce an intermediate point like R,
// this problem disappears"), and a turn taken from a sensed state within the sensing error of the
// corner lets the controller aim past the corner over the obstacle (Fig. 3-13). The post-process
// splits every segment longer than `max_spacing` (normalized, θ counted) into equal straight pieces
// no shorter than `min_spacing` in x–y (the sensing ball's diameter: points any closer could not be
// told apart; so a turn in place is never split), and with
// `turns` adds an approach point `min_spacing` before each turn (when the segment is long enough to
// keep both of its pieces at least `min_spacing` long), so the corner is reached along the path.
// Every new waypoint is the centre of a path cell, so the path's cells, and with them its
// collision-freedom, are unchanged; only the waypoints and the segments between them are.
#include "core/plan/planner.h"

namespace lcnp {

struct IntermediateOptions {
  bool enabled = false;     // the engine post-processes its plans only when set
  double max_spacing = 0;   // normalized metres (x, y, d_max·θ); ≤ 0: 4 × min_spacing
  double min_spacing = 0;   // metres; ≤ 0: two grid cells (the engine passes the sensing ball's diameter)
  bool turns = true;        // an approach point before each turn
  double d_max = 0;         // the object's d_max for the θ part of the spacing
};

/// The path with intermediate points (a path with fewer than two cells comes back as it is).
PlannedPath withIntermediatePoints(const GridSpec& spec, const PlannedPath& path, const IntermediateOptions& opt);

/// Waypoint gaps longer than max_spacing (normalized metres), and shorter than min_spacing (x–y, the
/// sensor-resolution check's measure), along a path (the same defaults as withIntermediatePoints).
struct SpacingCount {
  int gaps = 0, long_gaps = 0, short_gaps = 0;
};
SpacingCount waypointSpacing(const GridSpec& spec, const PlannedPath& path, const IntermediateOptions& opt);

} // namespace lcnp
