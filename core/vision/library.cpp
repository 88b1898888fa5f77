#include "core/vision/library.h"
#include "core/util/error.h"
#include "core/vision/frame_source.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cctype>
#include <filesystem>

namespace lcnp {

namespace fs = std::filesystem;

std::vector<Model> loadModelDir(const std::string& dir, const ModelParams& p) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(dir, "", "no such model folder");
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (e.is_regular_file() && ext == ".png") files.push_back(e.path());
  }
  if (files.empty()) throw InputError(dir, "", "the model folder holds no PNG image (one image per model, named after it)");
  std::sort(files.begin(), files.end());
  std::vector<Model> out;
  for (const fs::path& f : files) {
    cv::Mat g = readGrayImage(f.string());
    try {
      out.push_back(buildModel(g, f.stem().string(), p));
    } catch (const InputError& e) {
      throw InputError(f.string(), "", e.reason);
    }
  }
  return out;
}

Calibration sceneCalibration(const Scene& s, bool* from_scene) {
  if (from_scene) *from_scene = !s.camera_json.empty();
  if (s.camera_json.empty()) return defaultSyntheticCamera(s.workspace).calib;
  try {
    return parseCalibration(s.camera_json);
  } catch (const InputError& e) {
    throw InputError(s.source_file, e.json_path, e.reason);
  }
}

namespace {
Vec2 workspaceCentre(const Scene& s) {
  return {0.5 * (s.workspace.xmin + s.workspace.xmax), 0.5 * (s.workspace.ymin + s.workspace.ymax)};
}
std::vector<Model> sceneModels(const Scene& s, const Calibration& c, const ModelParams& p, double blur_px) {
  cv::Matx22d A = tableToImageJacobian(c, workspaceCentre(s));
  std::vector<Model> out;
  for (size_t i = 0; i < s.objects.size(); ++i) {
    try {
      out.push_back(buildModelFromPolygon(s.objects[i].polygon, A, s.objects[i].id, p, 50, 200, blur_px));
    } catch (const InputError& e) {
      throw InputError(s.source_file, "/objects/" + std::to_string(i), e.reason);
    }
  }
  if (out.empty()) throw InputError(s.source_file, "/objects", "the scene has no object to look for");
  return out;
}
} // namespace

std::vector<Model> modelsFromScene(const Scene& s, const Calibration& c, const ModelParams& p) {
  return sceneModels(s, c, p, 0.8);
}

std::vector<Model> modelsFromScene(const Scene& s, const Calibration& c, const VisionParams& v) {
  return sceneModels(s, c, v.model, v.model_blur_px);
}

VisionScale sceneVisionScale(const Scene& s, const Calibration& c, const std::vector<std::string>& ids) {
  std::vector<Polygon> polys;
  for (const Object& o : s.objects)
    if (ids.empty() || std::find(ids.begin(), ids.end(), o.id) != ids.end()) polys.push_back(o.polygon);
  for (const std::string& id : ids)
    if (!s.findObject(id)) throw InputError(s.source_file, "/objects", "no object '" + id + "' in the scene");
  if (polys.empty()) throw InputError(s.source_file, "/objects", "the scene has no object to look for");
  return visionScaleOf(c, workspaceCentre(s), polys);
}

VisionParams sceneVisionParams(const Scene& s, const Calibration& c, const std::vector<std::string>& ids) {
  return visionParamsFor(sceneVisionScale(s, c, ids));
}

cv::Mat obstacleEdgeMask(const Scene& s, const Calibration& c, double width_px) {
  if (s.obstacles.empty()) return {};
  cv::Mat mask(c.height, c.width, CV_8U, cv::Scalar(0));
  constexpr int shift = 4;
  auto draw = [&](const Loop& loop) {
    std::vector<cv::Point> pts;
    for (Vec2 v : loop) {
      Vec2 p = tableToImage(c, v);
      pts.push_back({int(std::lround(p.x * (1 << shift))), int(std::lround(p.y * (1 << shift)))});
    }
    cv::polylines(mask, std::vector<std::vector<cv::Point>>{pts}, true, cv::Scalar(255), std::max(1, int(std::lround(width_px))),
                  cv::LINE_8, shift);
  };
  for (const Obstacle& o : s.obstacles) {
    draw(o.polygon.outer);
    for (const Loop& h : o.polygon.holes) draw(h);
  }
  return mask;
}

nlohmann::json detectionToJson(const Detection& d) {
  nlohmann::json outline = nlohmann::json::array();
  for (Vec2 v : d.outline) outline.push_back({v.x, v.y});
  nlohmann::json j{{"model", d.model},
                   {"x_px", d.pose.x},
                   {"y_px", d.pose.y},
                   {"theta_deg", radToDeg(d.pose.theta)},
                   {"score", d.score},
                   {"ambiguous", d.ambiguous},
                   {"symmetry_order", d.symmetry_order},
                   {"outline_px", outline}};
  if (d.table) {
    j["x_m"] = d.table->x;
    j["y_m"] = d.table->y;
    j["theta_table_deg"] = radToDeg(d.table->theta);
  }
  return j;
}

nlohmann::json detectionsToJson(const std::vector<Detection>& ds) {
  nlohmann::json a = nlohmann::json::array();
  for (const Detection& d : ds) a.push_back(detectionToJson(d));
  return a;
}

nlohmann::json calibrationPointsJson(const Calibration& c) {
  nlohmann::json pts = nlohmann::json::array();
  for (const auto& p : c.points) pts.push_back({{"table", {p.table.x, p.table.y}}, {"image", {p.image.x, p.image.y}}});
  return {{"image_size", {c.width, c.height}}, {"points", pts}, {"mirrored", isMirrored(c)}};
}

} // namespace lcnp
