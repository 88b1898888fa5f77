#pragma once
// Polygon → triangles for renderers that fill only triangles (the GUI's draw lists, WebGL).
// Ear clipping after bridging each hole into the outer loop; small polygons, O(n²) per ear.
#include "core/geom/polygon.h"

#include <array>
#include <vector>

namespace lcnp {

using Triangle2 = std::array<Vec2, 3>;

/// Triangles covering the polygon (outer minus holes), each CCW. A degenerate input (fewer than
/// three vertices, zero area) gives no triangles; a loop ear clipping cannot finish is fanned.
std::vector<Triangle2> triangulate(const Polygon& poly);

} // namespace lcnp
