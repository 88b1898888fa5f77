#include "core/session/arm_preview.h"

#include "core/arm/push_motion.h"

namespace lcnp {

nlohmann::json armPreviewStatus(const PushAction& push, const Scene& scene, const Polygon& object) {
  static const PumaModel model = puma560();
  RigGeometry g;
  g.workspace = scene.workspace;
  std::vector<TableObject> objects;
  for (const Obstacle& o : scene.obstacles)
    if (!o.wall) objects.push_back({o.id, o.polygon, g.tallest_object});  // walls bound the table: the pusher stays inside
  objects.push_back({"object", object, g.tallest_object});
  PushPlan p = planPush(model, g, pumaQr(), push.start, push.delta, objects);  // from the ready pose
  nlohmann::json arm = nlohmann::json::object();
  if (p.ok && !p.joints.empty()) {
    nlohmann::json wp = nlohmann::json::array();
    for (const PushWaypoint& w : p.waypoints) wp.push_back({w.tip.x(), w.tip.y(), w.tip.z()});
    arm["waypoints"] = wp;
    // the joints at the end of the descent: the pusher is at the push's start, ready to push
    size_t at = p.joints.size() - 1;
    for (size_t s = 0; s < p.move.size(); ++s)
      if (p.move[s] == 1) at = s + 1;
    const Joints& q = p.joints[at];
    nlohmann::json frames = nlohmann::json::array();
    for (const Eigen::Isometry3d& f : linkFrames(model, q)) frames.push_back({f.translation().x(), f.translation().y(), f.translation().z()});
    arm["frames"] = frames;
    const Eigen::Vector3d tip = p.waypoints[1].tip;
    arm["tool"] = {tip.x(), tip.y(), tip.z()};
    nlohmann::json joints = nlohmann::json::array();
    for (int i = 0; i < 6; ++i) joints.push_back(q[i]);
    arm["joints"] = joints;
    arm["trajectory_progress"] = 0.0;
  }
  const nlohmann::json table = {{"origin", {g.table_origin.x(), g.table_origin.y(), g.table_origin.z()}}, {"yaw", g.table_yaw},
                                {"workspace", {g.workspace.xmin, g.workspace.ymin, g.workspace.xmax, g.workspace.ymax}}};
  return {{"kind", "preview"}, {"table", table}, {"ok", p.ok}, {"reason", p.reason}, {"duration_s", p.ok ? p.duration() : 0.0}, {"arm", arm}};
}

} // namespace lcnp
