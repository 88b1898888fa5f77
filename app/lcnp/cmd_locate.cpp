// lcnp locate: find the models of a library in one camera image (§5.3.2) and print their poses.
#include "app/lcnp/cli.h"
#include "core/scene/scene_io.h"
#include "core/scene/json_read.h"
#include "core/util/error.h"
#include "core/util/files.h"
#include "core/vision/frame_source.h"
#include "core/vision/library.h"

#include <opencv2/core/utility.hpp>

#include <chrono>
#include <cstdio>
#include <iostream>

using namespace lcnp;
using nlohmann::json;

namespace {

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// --camera FILE: a JSON file holding the camera object itself or a document with a "camera" key.
Calibration readCameraFile(const std::string& path) {
  std::string text = jsonread::readBounded(path);
  try {
    json j = jsonread::parseText(text, path);
    if (j.is_object() && j.contains("camera")) return parseCalibration(j["camera"].dump());
    return parseCalibration(text);
  } catch (const InputError& e) {
    throw InputError(path, e.json_path, e.reason);
  }
}

int run(const cli::Args& a) {
  if (a.positional.size() != 1)
    throw InputError("", "", "expects one IMAGE, got " + std::to_string(a.positional.size()) + " arguments");
  if (a.has("--models") == a.has("--scene")) throw InputError("", "", "give exactly one of --models DIR and --scene SCENE");
  const std::string imagePath = a.positional[0];
  cv::Mat img = readGrayImage(imagePath);

  auto t0 = std::chrono::steady_clock::now();
  std::vector<Model> models;
  Calibration calib;
  bool calibFromFile = false;
  Scene s;
  if (a.has("--scene")) {
    s = loadScene(resolveScenePath(a.str("--scene")));
    calib = sceneCalibration(s, &calibFromFile);
    if (!calibFromFile)
      std::cerr << "lcnp locate: the scene has no \"camera\"; assuming the default synthetic camera (512 × 484, 1 px/mm, seen from below)\n";
    models = modelsFromScene(s, calib);
  } else {
    models = loadModelDir(a.str("--models"));
  }
  if (a.has("--camera")) {
    calib = readCameraFile(a.str("--camera"));
    calibFromFile = true;
  }
  bool haveCalib = a.has("--scene") || calibFromFile;
  if (haveCalib && (img.cols != calib.width || img.rows != calib.height))
    std::cerr << "lcnp locate: warning: the image is " << img.cols << " × " << img.rows << " but the calibration is for "
              << calib.width << " × " << calib.height << "\n";
  double modelsMs = msSince(t0);

  HoughParams hp;
  hp.min_score = a.num("--min-score", hp.min_score);
  if (!(hp.min_score >= 0 && hp.min_score <= 1)) throw InputError("", "", "--min-score expects a number in [0, 1]");
  std::unique_ptr<Recognizer> rec;
  if (a.has("--peer")) rec = std::make_unique<GuilRecognizer>();
  else {
    auto h = std::make_unique<HoughRecognizer>(hp);
    // the scene's obstacles are known: their edges neither vote nor count against a part touching them
    if (a.has("--scene") && !a.has("--no-mask") && img.cols == calib.width && img.rows == calib.height)
      h->setStaticMask(obstacleEdgeMask(s, calib));
    rec = std::move(h);
  }
  for (const Model& m : models) rec->addModel(m);

  auto t1 = std::chrono::steady_clock::now();
  std::vector<Detection> dets = rec->locate(img);
  double wallMs = msSince(t1);
  if (haveCalib) attachTablePoses(dets, calib);

  if (a.json()) {
    json names = json::array();
    for (const Model& m : models) names.push_back(m.name);
    json out{{"image", imagePath},
             {"width", img.cols},
             {"height", img.rows},
             {"recognizer", rec->name()},
             {"models", names},
             {"calibrated", haveCalib},
             {"detections", detectionsToJson(dets)},
             {"models_ms", modelsMs},
             {"wall_ms", wallMs}};
    cli::printJson(out);
    return 0;
  }
  std::printf("%s: %d × %d, %zu model(s), %s\n", imagePath.c_str(), img.cols, img.rows, models.size(), rec->name().c_str());
  if (dets.empty()) std::printf("  nothing found\n");
  for (const Detection& d : dets) {
    std::printf("  %-16s x %7.2f px  y %7.2f px  θ %7.2f°  score %.2f%s", d.model.c_str(), d.pose.x, d.pose.y,
                radToDeg(d.pose.theta), d.score,
                d.ambiguous ? (d.symmetry_order > 1 ? ("  ambiguous (θ modulo " + std::to_string(360 / d.symmetry_order) + "°)").c_str()
                                                    : "  ambiguous")
                            : "");
    if (d.table) std::printf("\n  %-16s table x %.4f m  y %.4f m  θ %.2f°", "", d.table->x, d.table->y, radToDeg(d.table->theta));
    std::printf("\n");
  }
  std::printf("  wall time %.1f ms (models built in %.1f ms)\n", wallMs, modelsMs);
  return 0;
}

const cli::Register reg({"locate",
                         "find objects' poses in a camera image (Hough recognizer of §5.3.2)",
                         "usage: lcnp locate IMAGE (--models DIR | --scene SCENE) [--camera FILE] [--min-score S] [--peer] [--no-mask] [--json]\n"
                         "\n"
                         "Finds each model at most once in IMAGE (the object dark on a bright table) and prints where\n"
                         "its reference point lands (x right, y down, origin at the top-left pixel's centre), its\n"
                         "rotation θ (counter-clockwise as the image is displayed) and a score in [0, 1]. A model with\n"
                         "rotational symmetry is reported as ambiguous with θ modulo its period.\n"
                         "\n"
                         "  --models DIR     one PNG per model, named after it; reference point = the image centre\n"
                         "                   ((w-1)/2, (h-1)/2), θ = 0 as drawn\n"
                         "  --scene SCENE    models from the scene's objects through its \"camera\" calibration (or the\n"
                         "                   default synthetic camera); poses are also given in the table frame, and\n"
                         "                   the obstacles' edges are masked out (--no-mask keeps them)\n"
                         "  --camera FILE    a calibration (JSON: the camera object, or a scene holding one)\n"
                         "  --min-score S    report only detections scoring at least S (default 0.6)\n"
                         "  --peer           use OpenCV's GeneralizedHoughGuil instead (slow: seconds per model)\n"
                         "  --json           {\"detections\": [{\"model\", \"x_px\", \"y_px\", \"theta_deg\", \"score\",\n"
                         "                   \"ambiguous\", ... \"x_m\", \"y_m\", \"theta_table_deg\"}], \"wall_ms\", ...}\n"
                         "\n"
                         "Exit code 2 on bad input (missing or unreadable image, empty model folder, bad scene).",
                         {{"--models", 1}, {"--scene", 1}, {"--camera", 1}, {"--min-score", 1}, {"--peer", 0}, {"--no-mask", 0}, {"--json", 0}},
                         run});

}  // namespace
