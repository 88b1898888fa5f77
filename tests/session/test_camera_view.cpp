// Session::camera(): the synthetic under-table frame of the current pose and what the recognizer finds.
#include "core/session/session.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace lcnp;

namespace {
void quick(Session& s) {
  s.setParams({{"grid_nx", 64}, {"grid_ny", 64}, {"grid_nt", 36}, {"push_levels", 1}, {"k", 2}, {"l", 3}});
}
const nlohmann::json* findModel(const nlohmann::json& ds, const std::string& name) {
  for (const auto& d : ds)
    if (d.value("model", "") == name) return &d;
  return nullptr;
}
} // namespace

TEST(CameraView, EmptySessionHasNoFrameAndSaysWhy) {
  Session s;
  CameraView v = s.camera();
  EXPECT_EQ(v.frame, nullptr);
  EXPECT_FALSE(v.message.empty());
  EXPECT_TRUE(framePng(v).empty());
}

TEST(CameraView, SyntheticFrameShowsTheObjectAtItsStartAndTheRecognizerFindsIt) {
  Session s;
  s.loadScene("open-table");
  auto snap = s.snapshot();
  CameraView v = s.camera(true);
  ASSERT_NE(v.frame, nullptr);
  EXPECT_EQ(v.source, "synthetic");
  EXPECT_GT(v.frame->width, 100);
  EXPECT_EQ(v.frame->pixels.size(), size_t(v.frame->width) * v.frame->height);
  const nlohmann::json* d = findModel(v.detections, snap->task.object);
  ASSERT_NE(d, nullptr) << v.detections.dump();
  ASSERT_TRUE(d->contains("x_m"));
  EXPECT_NEAR((*d)["x_m"].get<double>(), snap->task.start.x, 0.003);
  EXPECT_NEAR((*d)["y_m"].get<double>(), snap->task.start.y, 0.003);
  if (!(*d)["ambiguous"].get<bool>()) {
    double dt = std::remainder(degToRad((*d)["theta_table_deg"].get<double>()) - snap->task.start.theta, 2 * M_PI);
    EXPECT_LT(std::abs(dt), degToRad(2.0));
  }
  // The PNG decodes to the frame's size (checked by its IHDR), and a pixel maps back to the table.
  std::vector<uint8_t> png = framePng(v);
  ASSERT_GT(png.size(), 24u);
  EXPECT_EQ(png[1], 'P');
  int w = (png[16] << 24) | (png[17] << 16) | (png[18] << 8) | png[19];
  EXPECT_EQ(w, v.frame->width);
  Vec2 t = imageToTable(v, {(*d)["x_px"].get<double>(), (*d)["y_px"].get<double>()});
  EXPECT_NEAR(t.x, (*d)["x_m"].get<double>(), 1e-6);
  EXPECT_NEAR(t.y, (*d)["y_m"].get<double>(), 1e-6);
  nlohmann::json j = toJson(v);
  EXPECT_EQ(j["width"], v.frame->width);
  EXPECT_TRUE(j["calibration"].contains("image_to_table"));
}

TEST(CameraView, FollowsTheObjectDuringARun) {
  Session s;
  s.loadScene("open-table");
  quick(s);
  s.setParams({{"sensing_noise", false}, {"control_noise", false}});
  for (int i = 0; i < 6; ++i) s.step();
  auto snap = s.snapshot();
  ASSERT_TRUE(snap->true_pose.has_value());
  CameraView v = s.camera(true);
  const nlohmann::json* d = findModel(v.detections, snap->task.object);
  ASSERT_NE(d, nullptr);
  EXPECT_NEAR((*d)["x_m"].get<double>(), snap->true_pose->x, 0.003);
  EXPECT_NEAR((*d)["y_m"].get<double>(), snap->true_pose->y, 0.003);
  EXPECT_EQ(s.backendStatus()["backend"], "sim");
  EXPECT_TRUE(s.backendStatus()["live"].get<bool>());
  EXPECT_EQ(s.runLogSoFar().size(), s.runLog().size());
}
