#pragma once
// Shared by the vision tests: the thesis's four parts, a scene holding them, random poses.
#include "core/scene/scene.h"
#include "core/vision/frame_source.h"
#include "core/vision/recognizer.h"

#include <random>

namespace lcnp::testing {

inline Polygon inches(std::initializer_list<Vec2> pts) {
  Polygon p;
  for (Vec2 v : pts) p.outer.push_back(0.0254 * v);
  normalizeOrientation(p);
  return centredOnCentroid(p);
}

inline Object object(const std::string& id, Polygon p) {
  Object o;
  o.id = id;
  o.polygon = std::move(p);
  return o;
}

/// L with 1 × 3 in arms, a 2 × 3 in right triangle, a 2 in square, a 1 × 6 in bar.
inline Scene partsScene() {
  Scene s;
  s.name = "vision-parts";
  s.objects.push_back(object("l-shape", inches({{0, 0}, {3, 0}, {3, 1}, {1, 1}, {1, 3}, {0, 3}})));
  s.objects.push_back(object("triangle", inches({{0, 0}, {3, 0}, {0, 2}})));
  s.objects.push_back(object("square", inches({{0, 0}, {2, 0}, {2, 2}, {0, 2}})));
  s.objects.push_back(object("bar", inches({{0, 0}, {6, 0}, {6, 1}, {0, 1}})));
  return s;
}

/// Random non-touching poses of all the scene's objects inside the workspace.
inline std::vector<PlacedObject> randomPoses(const Scene& s, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(s.workspace.xmin, s.workspace.xmax), ut(0, kTwoPi);
  std::vector<PlacedObject> out;
  for (int attempt = 0; attempt < 1000 && out.size() < s.objects.size(); ++attempt) {
    const Object& o = s.objects[out.size()];
    double r = maxRadius(o.polygon);
    Pose2 p{ux(rng), ux(rng), ut(rng)};
    if (p.x - r < s.workspace.xmin + 0.01 || p.x + r > s.workspace.xmax - 0.01 || p.y - r < s.workspace.ymin + 0.01 ||
        p.y + r > s.workspace.ymax - 0.01)
      continue;
    bool clear = true;
    for (const PlacedObject& q : out)
      clear &= std::hypot(q.pose.x - p.x, q.pose.y - p.y) > r + maxRadius(s.findObject(q.id)->polygon) + 0.005;
    if (clear) out.push_back({o.id, p});
    else if (attempt % 100 == 99) out.clear();
  }
  return out;
}

/// Models of the scene's objects as the camera sees them at the workspace centre.
inline std::vector<Model> sceneModels(const Scene& s, const Calibration& c) {
  Vec2 mid{0.5 * (s.workspace.xmin + s.workspace.xmax), 0.5 * (s.workspace.ymin + s.workspace.ymax)};
  std::vector<Model> ms;
  for (const Object& o : s.objects) ms.push_back(buildModelFromPolygon(o.polygon, tableToImageJacobian(c, mid), o.id));
  return ms;
}

/// Angle difference modulo a period (radians), in [0, period/2].
inline double angleErrMod(double a, double b, double period) {
  double d = std::fmod(std::abs(a - b), period);
  return std::min(d, period - d);
}

} // namespace lcnp::testing
