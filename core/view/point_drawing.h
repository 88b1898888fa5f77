#pragma once
// What the point-robot view draws (§1.2, Fig. 1-17, §1.2.3), as plain data built from a point scene
// and its last runs: the studio draws it with ImGui, the browser (web/static/point.js) from its JSON
// (the drawing command). Lattice units, y up.
#include "core/point/point_domain.h"

#include <nlohmann/json.hpp>

#include <array>
#include <string>
#include <vector>

namespace lcnp {

/// One method's run: its true points and, per action, the context it read (−1: none).
struct PointTrace {
  std::string method;  // pointMethodName
  std::string label;   // for the legend
  std::string colour;  // "#rrggbb", the studio's and the browser's
  bool success = false;
  int steps = 0;
  std::vector<std::array<int, 2>> points;  // trail, start first
  std::vector<int> contexts;               // per action, contexts[i] read at points[i]
};

struct PointDrawing {
  std::string scene;                          // "fig1-3", "fig1-4b"
  std::array<double, 4> view{};               // xmin, ymin, xmax, ymax: what to show
  std::vector<std::array<double, 2>> outline; // the obstacle (floor, hole, step)
  std::array<double, 2> start{};
  double start_radius = 0;
  std::array<double, 2> goal{};
  std::vector<std::array<double, 2>> nominal;  // the nominal path: start, the hole's top, its bottom
  std::vector<PointTrace> traces;              // after a run (empty before one)
};

/// The lattice neighbours a context marks as walls (Fig. 1-13): +x, −x, +y, −y as offsets.
std::vector<std::array<int, 2>> contextWalls(int context);

PointDrawing drawPointScene(const std::string& name, const PointScene& scene,
                            const std::vector<std::pair<PointMethod, PointRun>>& runs);
nlohmann::json toJson(const PointDrawing& d);

} // namespace lcnp
