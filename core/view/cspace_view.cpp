#include "core/view/cspace_view.h"

#include <cmath>

namespace lcnp {

SliceDrawing drawSlice(const OccupancyGrid& grid, int k, const Polygon& objectLocal,
                       const std::vector<Polygon>& obstacles) {
  const GridSpec& spec = grid.spec;
  SliceDrawing s;
  s.k = ((k % spec.nt) + spec.nt) % spec.nt;
  s.theta = s.k * spec.dtheta();
  s.nx = spec.nx;
  s.ny = spec.ny;
  s.workspace = spec.workspace;
  if (grid.occ.size() == spec.cellCount()) {
    const uint8_t* p = grid.slice(s.k);
    s.occupied.assign(p, p + size_t(spec.nx) * spec.ny);
  }
  if (!objectLocal.outer.empty())
    for (const Polygon& o : obstacles) {
      std::vector<Segment> b = cobstacleBoundary(objectLocal, o, s.theta);
      s.boundary.insert(s.boundary.end(), b.begin(), b.end());
    }
  return s;
}

std::vector<uint8_t> sliceRgba(const SliceDrawing& s) {
  auto bytes = [](Rgba c) {
    return std::array<uint8_t, 4>{uint8_t(c.r * 255 + 0.5f), uint8_t(c.g * 255 + 0.5f), uint8_t(c.b * 255 + 0.5f),
                                  uint8_t(c.a * 255 + 0.5f)};
  };
  const auto freeC = bytes(roleColour(Role::FreeCell)), occC = bytes(roleColour(Role::OccupiedCell));
  std::vector<uint8_t> out(s.occupied.size() * 4);
  for (size_t i = 0; i < s.occupied.size(); ++i) {
    const auto& c = s.occupied[i] ? occC : freeC;
    for (int n = 0; n < 4; ++n) out[4 * i + size_t(n)] = c[size_t(n)];
  }
  return out;
}

namespace {

CellBox markOf(const OccupancyGrid& grid, Cell c) {
  const GridSpec& spec = grid.spec;
  CellBox m;
  m.cell = c;
  const double x0 = spec.workspace.xmin + c.i * spec.dx(), y0 = spec.workspace.ymin + c.j * spec.dy();
  m.rect = {x0, y0, x0 + spec.dx(), y0 + spec.dy()};
  m.theta = (((c.k % spec.nt) + spec.nt) % spec.nt) * spec.dtheta();
  m.in_grid = c.i >= 0 && c.i < spec.nx && c.j >= 0 && c.j < spec.ny;
  m.occupied = grid.occupied(c);
  return m;
}

} // namespace

ContextHighlight contextHighlight(const OccupancyGrid& grid, Cell c) {
  ContextHighlight h;
  h.current = markOf(grid, c);
  h.current.role = Role::CurrentCell;
  h.bits = grid.context(c);
  for (int d = 0; d < 6; ++d) {
    CellBox m = markOf(grid, grid.spec.neighbour(c, d));
    m.role = m.occupied ? Role::NeighbourOccupied : Role::NeighbourFree;
    h.neighbours[size_t(d)] = m;
    h.bit_string.push_back((h.bits >> d) & 1 ? '1' : '0');
  }
  return h;
}

FacetDrawing drawFacets(const FacetMesh& mesh, const Box2& ws) {
  FacetDrawing d;
  const double sx = 1.0 / (ws.xmax - ws.xmin), sy = 1.0 / (ws.ymax - ws.ymin), st = 1.0 / kTwoPi;
  d.positions.reserve(mesh.triangles.size() * 3);
  d.normals.reserve(mesh.triangles.size() * 3);
  const int nv = int(mesh.vertices.size());
  for (const auto& t : mesh.triangles) {
    if (t[0] < 0 || t[1] < 0 || t[2] < 0 || t[0] >= nv || t[1] >= nv || t[2] >= nv) continue;
    std::array<double, 3> p[3];
    for (int n = 0; n < 3; ++n) {
      const auto& v = mesh.vertices[size_t(t[size_t(n)])];
      p[n] = {(v[0] - ws.xmin) * sx, (v[1] - ws.ymin) * sy, v[2] * st};
    }
    const double ax = p[1][0] - p[0][0], ay = p[1][1] - p[0][1], az = p[1][2] - p[0][2];
    const double bx = p[2][0] - p[0][0], by = p[2][1] - p[0][1], bz = p[2][2] - p[0][2];
    double nx = ay * bz - az * by, ny = az * bx - ax * bz, nz = ax * by - ay * bx;
    const double len = std::sqrt(nx * nx + ny * ny + nz * nz);
    if (!(len > 1e-14)) continue;
    nx /= len, ny /= len, nz /= len;
    for (int n = 0; n < 3; ++n) {
      d.positions.push_back({float(p[n][0]), float(p[n][1]), float(p[n][2])});
      d.normals.push_back({float(nx), float(ny), float(nz)});
    }
  }
  return d;
}

std::array<float, 3> cubePoint(const Pose2& p, const Box2& ws) {
  return {float((p.x - ws.xmin) / (ws.xmax - ws.xmin)), float((p.y - ws.ymin) / (ws.ymax - ws.ymin)),
          float(wrapTwoPi(p.theta) / kTwoPi)};
}

} // namespace lcnp
