#include "fixtures.h"
#include "core/scene/scene_io.h"
#include "core/vision/library.h"

#include <gtest/gtest.h>

#include <map>
#include <set>

using namespace lcnp;
using namespace lcnp::testing;

// Every shape of assets/shapes/, alone on the table at random poses: found within 1 px and 1°
// (modulo its symmetry, which must then be reported as ambiguous).
TEST(LibraryShapes, EachShapeIsLocatedAtRandomPoses) {
  std::vector<std::string> ids = listShapes();
  if (ids.empty()) GTEST_SKIP() << "no shape library";
  Scene s;
  for (const std::string& id : ids) s.objects.push_back(object(id, loadShape(id)));
  SyntheticCamera cam = defaultSyntheticCamera(s.workspace);
  std::vector<Model> models = sceneModels(s, cam.calib);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ut(0, kTwoPi), uxy(-0.05, 0.05);
  for (size_t i = 0; i < ids.size(); ++i) {
    HoughRecognizer rec;
    rec.addModel(models[i]);
    for (int k = 0; k < 2; ++k) {
      Pose2 pose{0.2286 + uxy(rng), 0.2286 + uxy(rng), ut(rng)};
      auto dets = rec.locate(renderFrame(cam, s, {{ids[i], pose}}, 10 * i + k));
      ASSERT_EQ(dets.size(), 1u) << ids[i] << " pose " << k;
      const Detection& d = dets[0];
      ImagePose t = tableToImagePose(cam.calib, pose);
      int order = models[i].symmetry_order;
      double period = order > 1 ? kTwoPi / order : kTwoPi;
      std::printf("[shapes] %-18s sym %d score %.2f err %.2f px %.2f°\n", ids[i].c_str(), order, d.score,
                  std::hypot(d.pose.x - t.x, d.pose.y - t.y), order == 0 ? 0.0 : radToDeg(angleErrMod(d.pose.theta, t.theta, period)));
      EXPECT_LE(std::hypot(d.pose.x - t.x, d.pose.y - t.y), 1.0) << ids[i];
      if (order != 0) {
        EXPECT_LE(radToDeg(angleErrMod(d.pose.theta, t.theta, period)), 1.0) << ids[i];
      }
      EXPECT_EQ(d.ambiguous, order != 1) << ids[i];
    }
  }
}

// Every environment of assets/environments/: each sampled task's object at its start (the first's also at its goal), with the
// obstacles in view (dark too), is located through the scene's models.
TEST(LibraryEnvironments, ObjectsAreLocatedAmongTheObstacles) {
  std::vector<std::string> envs = listEnvironments();
  if (envs.empty()) GTEST_SKIP() << "no environment library";
  int checked = 0;
  for (const std::string& name : envs) {
    Scene s = loadScene(resolveScenePath(name));
    // A deterministic sample of the 600-task library: the first 2 tasks of each label (the
    // hand-placed ones come first), with only their objects as models.
    std::map<std::string, int> taken;
    std::vector<Task> sample;
    std::set<std::string> used;
    for (const Task& t : s.tasks)
      if (taken[t.label]++ < 2) sample.push_back(t), used.insert(t.object);
    s.tasks = sample;
    std::vector<Object> objects;
    for (const Object& o : s.objects)
      if (used.count(o.id)) objects.push_back(o);
    s.objects = objects;
    SyntheticCamera cam = defaultSyntheticCamera(s.workspace);
    HoughRecognizer rec;
    for (const Model& m : sceneModels(s, cam.calib)) rec.addModel(m);
    rec.setStaticMask(obstacleEdgeMask(s, cam.calib));
    // each task's object alone at its start and at its goal (tasks are separate: their
    // objects' poses may overlap one another)
    std::vector<std::pair<bool, std::vector<PlacedObject>>> frames;
    for (const Task& t : s.tasks) {
      frames.push_back({false, {{t.object, t.start}}});
      if (&t == &s.tasks.front()) frames.push_back({true, {{t.object, t.goal}}});
    }
    for (const auto& [goal, placed] : frames) {
      cv::Mat frame = renderFrame(cam, s, placed, 3);
      auto dets = rec.locate(frame);
      for (const PlacedObject& p : placed) {
        const Detection* d = nullptr;
        for (const Detection& x : dets) if (x.model == p.id) d = &x;
        ASSERT_NE(d, nullptr) << name << ": " << p.id << (goal ? " at goal" : " at start");
        ImagePose t = tableToImagePose(cam.calib, p.pose);
        double period = d->symmetry_order > 1 ? kTwoPi / d->symmetry_order : kTwoPi;
        std::printf("[envs] %-14s %-10s %s err %.2f px %.2f° score %.2f (%zu detections)\n", name.c_str(), p.id.c_str(),
                    goal ? "goal " : "start", std::hypot(d->pose.x - t.x, d->pose.y - t.y),
                    radToDeg(angleErrMod(d->pose.theta, t.theta, period)), d->score, dets.size());
        EXPECT_LE(std::hypot(d->pose.x - t.x, d->pose.y - t.y), 1.0) << name << " " << p.id;
        EXPECT_EQ(dets.size(), 1u) << name << ": absent models reported on the obstacles";
        for (const Detection& x : dets)
          if (&x != d) std::printf("    extra %s at (%.1f, %.1f) score %.2f\n", x.model.c_str(), x.pose.x, x.pose.y, x.score);
        EXPECT_LE(radToDeg(angleErrMod(d->pose.theta, t.theta, period)), 1.0) << name << " " << p.id;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 0);
}

TEST(LibraryEnvironments, PartPushedAgainstAWallKeepsItsScoreWithTheStaticMask) {
  Scene s = loadScene(resolveScenePath("peg-in-hole"));
  ASSERT_FALSE(s.tasks.empty());
  const Object* peg = s.findObject(s.tasks.front().object);
  ASSERT_NE(peg, nullptr);
  SyntheticCamera cam = defaultSyntheticCamera(s.workspace);
  HoughRecognizer rec;
  for (const Model& m : sceneModels(s, cam.calib))
    if (m.name == peg->id) rec.addModel(m);
  rec.setStaticMask(obstacleEdgeMask(s, cam.calib));
  // lying flat on the bottom border wall (its inner face at y = 12.7 mm), in the middle of the table
  Box2 b = bounds(peg->polygon);
  Pose2 pose{0.2286, 0.0127 - b.ymin, 0.0};
  auto dets = rec.locate(renderFrame(cam, s, {{peg->id, pose}}, 4));
  ASSERT_EQ(dets.size(), 1u);
  ImagePose t = tableToImagePose(cam.calib, pose);
  EXPECT_LE(std::hypot(dets[0].pose.x - t.x, dets[0].pose.y - t.y), 1.0);
  EXPECT_GE(dets[0].score, 0.9) << "the edge on the wall counts neither for nor against";
}
