#include "core/view/car_drawing.h"

#include <cmath>

namespace lcnp {

std::vector<int> stepDirections(const std::vector<Pose2>& poses) {
  std::vector<int> dir;
  if (poses.size() < 2) return dir;
  dir.reserve(poses.size() - 1);
  int last = 1;
  for (size_t i = 0; i + 1 < poses.size(); ++i) {
    const Pose2& a = poses[i];
    const Pose2& b = poses[i + 1];
    // the displacement along the mean heading: an arc's chord makes half its turn with each end
    const double th = a.theta + 0.5 * wrapPi(b.theta - a.theta);
    const double along = (b.x - a.x) * std::cos(th) + (b.y - a.y) * std::sin(th);
    if (std::abs(along) > 1e-9) last = along > 0 ? 1 : -1;
    dir.push_back(last);
  }
  return dir;
}

Polygon carBodyAt(const Polygon& car_frame_body, const Pose2& q) { return transformed(car_frame_body, q); }

namespace {

std::vector<Vec2> points(const std::vector<Pose2>& poses) {
  std::vector<Vec2> out;
  out.reserve(poses.size());
  for (const Pose2& p : poses) out.push_back({p.x, p.y});
  return out;
}

} // namespace

CarDrawing drawCarScene(const CarScene& scene, const CarRunResult* run, double spacing) {
  CarDrawing d;
  d.workspace = scene.workspace;
  for (const Obstacle& o : scene.obstacles) {
    d.obstacles.push_back(o.polygon);
    d.obstacle_ids.push_back(o.id);
  }
  const Polygon body = carPolygon(scene.car);
  d.start = scene.start;
  d.goal = scene.goal;
  d.start_body = carBodyAt(body, scene.start);
  d.goal_body = carBodyAt(body, scene.goal);
  d.tolerance = scene.tolerance;
  if (!run) return d;
  if (spacing <= 0) spacing = scene.car.length * 2.0 / 3.0;

  const std::vector<Pose2>& path = run->path;
  const std::vector<int> dir = stepDirections(path);
  for (size_t i = 0; i < dir.size(); ++i) {
    const bool fwd = dir[i] > 0;
    if (d.path.empty() || d.path.back().forward != fwd) {
      if (!d.path.empty()) d.reversals.push_back({path[i].x, path[i].y});
      d.path.push_back({{{path[i].x, path[i].y}}, fwd});
    }
    d.path.back().points.push_back({path[i + 1].x, path[i + 1].y});
  }
  // outlines: the first pose, then every `spacing` metres, at each reversal and at the end
  double since = spacing;
  for (size_t i = 0; i < path.size(); ++i) {
    if (i > 0) since += std::hypot(path[i].x - path[i - 1].x, path[i].y - path[i - 1].y);
    const bool reversal = i > 0 && i < dir.size() && dir[i] != dir[i - 1];
    const bool last = i + 1 == path.size();
    if (since >= spacing || reversal || last) {
      const bool fwd = dir.empty() ? true : dir[std::min(i, dir.size() - 1)] > 0;
      d.outlines.push_back({path[i], carBodyAt(body, path[i]), fwd});
      since = 0;
    }
  }
  d.knots = points(run->plan.knots);
  d.track = points(run->track.poses);
  for (const std::vector<Pose2>& p : run->track.replanned) d.replanned.push_back(points(p));
  d.holonomic = points(run->holonomic_waypoints);
  d.plain = points(run->plain.poses);
  return d;
}

} // namespace lcnp
