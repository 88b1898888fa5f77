// The camera panel (Session::camera): the frame the backend sees and what the recognizer finds in it.
#include "core/session/session.h"
#include "core/vision/calibration.h"
#include "core/vision/library.h"
#include "core/vision/recognizer.h"
#include "core/vision/synthetic.h"

#include <opencv2/imgcodecs.hpp>

#include <chrono>

namespace lcnp {

namespace {

nlohmann::json matJson(const cv::Matx33d& m) {
  nlohmann::json j = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) j.push_back({m(r, 0), m(r, 1), m(r, 2)});
  return j;
}

} // namespace

// Models and the static-edge mask depend only on the scene; built once per scene and kept.
struct Session::CameraCache {
  std::shared_ptr<const Scene> scene;
  std::unique_ptr<HoughRecognizer> recognizer;
  PoseHints hints;
};

CameraView Session::camera(bool detect) const {
  CameraView v;
  auto snap = snapshot();
  if (!snap->scene) {
    v.message = "no scene loaded";
    return v;
  }
  const Scene& scene = *snap->scene;
  Calibration calib = sceneCalibration(scene);
  std::shared_ptr<const GrayImage> frame;
  if (auto w = liveWorld()) frame = w->lastFrame();
  if (frame) {
    v.source = snap->backend;
  } else {
    // The synthetic camera under the table: the pushed object where it is now, alone, as in the
    // simulated world (a library scene's other tasks' objects at their starts would pile up on the table).
    v.source = "synthetic";
    SyntheticCamera cam = defaultSyntheticCamera(scene.workspace);
    cam.calib = calib;
    const Pose2 now = snap->has_run ? snap->true_pose.value_or(snap->sensed) : snap->task.start;
    const std::vector<PlacedObject> placed = {{snap->task.object, now}};
    cv::Mat img = renderFrame(cam, scene, placed, snap->version + 1);
    auto g = std::make_shared<GrayImage>();
    g->width = img.cols;
    g->height = img.rows;
    g->pixels.assign(img.data, img.data + img.total());
    frame = g;
  }
  v.frame = frame;

  nlohmann::json cal = calibrationPointsJson(calib);
  cal["image_to_table"] = matJson(calib.image_to_table);
  cal["table_to_image"] = matJson(calib.table_to_image);
  cal["mirrored"] = isMirrored(calib);
  v.calibration = cal;

  if (detect && frame && frame->width > 0) {
    std::lock_guard<std::mutex> l(camera_mu_);
    if (!camera_cache_ || camera_cache_->scene != snap->scene) {
      camera_cache_ = std::make_shared<CameraCache>();
      CameraCache& cache = *camera_cache_;
      cache.scene = snap->scene;
      cache.recognizer = std::make_unique<HoughRecognizer>();
      for (const Model& m : modelsFromScene(scene, calib)) cache.recognizer->addModel(m);
      cache.recognizer->setStaticMask(obstacleEdgeMask(scene, calib));
    }
    CameraCache& cache = *camera_cache_;
    cv::Mat img(frame->height, frame->width, CV_8U, const_cast<uint8_t*>(frame->pixels.data()));
    auto t0 = std::chrono::steady_clock::now();
    try {
      std::vector<Detection> ds = cache.recognizer->locate(img, cache.hints);
      v.detect_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      cache.hints.clear();
      for (Detection& d : ds) {
        d.table = imageToTablePose(calib, d.pose);
        if (!d.ambiguous) cache.hints[d.model] = d.pose;
      }
      v.detections = detectionsToJson(ds);
    } catch (const std::exception& e) {
      v.message = std::string("recognizer: ") + e.what();
    }
  }
  return v;
}

nlohmann::json toJson(const CameraView& v) {
  return {{"source", v.source},
          {"width", v.frame ? v.frame->width : 0},
          {"height", v.frame ? v.frame->height : 0},
          {"stamp_s", v.frame ? v.frame->stamp_s : 0.0},
          {"detections", v.detections},
          {"calibration", v.calibration},
          {"detect_ms", v.detect_ms},
          {"message", v.message}};
}

std::vector<uint8_t> framePng(const CameraView& v) {
  if (!v.frame || v.frame->width <= 0) return {};
  cv::Mat img(v.frame->height, v.frame->width, CV_8U, const_cast<uint8_t*>(v.frame->pixels.data()));
  std::vector<uint8_t> out;
  cv::imencode(".png", img, out);
  return out;
}

Vec2 imageToTable(const CameraView& v, Vec2 pixel) {
  const auto& m = v.calibration.at("image_to_table");
  double x = m[0][0].get<double>() * pixel.x + m[0][1].get<double>() * pixel.y + m[0][2].get<double>();
  double y = m[1][0].get<double>() * pixel.x + m[1][1].get<double>() * pixel.y + m[1][2].get<double>();
  double w = m[2][0].get<double>() * pixel.x + m[2][1].get<double>() * pixel.y + m[2][2].get<double>();
  return {x / w, y / w};
}

} // namespace lcnp
