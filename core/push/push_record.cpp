#include "core/push/push_record.h"
#include "core/scene/json_read.h"

#include "core/util/error.h"
#include "core/util/files.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace lcnp {

namespace {

using nlohmann::json;

double number(const json& j, const std::string& file, const std::string& path) {
  if (!j.is_number()) throw InputError(file, path, "expected a number");
  const double v = j.get<double>();
  if (!std::isfinite(v)) throw InputError(file, path, "not a finite number");
  return v;
}

const json& member(const json& j, const char* key, const std::string& file) {
  if (!j.contains(key)) throw InputError(file, std::string("/") + key, "missing key");
  return j.at(key);
}

// Rows of `width` numbers.
std::vector<std::vector<double>> rows(const json& j, const char* key, size_t width, const std::string& file) {
  const json& a = member(j, key, file);
  const std::string base = std::string("/") + key;
  if (!a.is_array()) throw InputError(file, base, "expected an array of rows");
  std::vector<std::vector<double>> out;
  out.reserve(a.size());
  for (size_t i = 0; i < a.size(); ++i) {
    const std::string p = base + "/" + std::to_string(i);
    if (!a[i].is_array() || a[i].size() != width)
      throw InputError(file, p, "expected a row of " + std::to_string(width) + " numbers");
    std::vector<double> r(width);
    for (size_t k = 0; k < width; ++k) r[k] = number(a[i][k], file, p + "/" + std::to_string(k));
    out.push_back(std::move(r));
  }
  return out;
}

} // namespace

PushRecord parsePushRecord(const std::string& text, const std::string& file) {
  const json j = jsonread::parseText(text, file);
  if (!j.is_object()) throw InputError(file, "", "expected a JSON object");
  PushRecord r;
  r.file = file;
  if (j.contains("shape") && j["shape"].is_string()) r.shape = j["shape"].get<std::string>();
  if (j.contains("surface") && j["surface"].is_string()) r.surface = j["surface"].get<std::string>();
  r.pusher_radius = number(member(j, "pusher_radius_m", file), file, "/pusher_radius_m");
  if (!(r.pusher_radius >= 0)) throw InputError(file, "/pusher_radius_m", "must be >= 0");
  for (const auto& v : rows(j, "outline_object_frame_m", 2, file)) r.outline.push_back({v[0], v[1]});
  if (r.outline.size() < 3) throw InputError(file, "/outline_object_frame_m", "an outline needs at least 3 vertices");
  if (const auto why = loopProblem(r.outline)) throw InputError(file, "/outline_object_frame_m", *why);
  if (signedArea(r.outline) < 0) std::reverse(r.outline.begin(), r.outline.end());
  for (const auto& v : rows(j, "tip", 3, file)) r.tip.push_back({v[0], {v[1], v[2]}});
  for (const auto& v : rows(j, "object", 4, file)) r.object.push_back({v[0], {v[1], v[2], v[3]}});
  if (r.tip.size() < 2) throw InputError(file, "/tip", "needs at least 2 samples");
  if (r.object.empty()) throw InputError(file, "/object", "needs at least 1 sample");
  auto byTime = [](const auto& a, const auto& b) { return a.t < b.t; };
  std::stable_sort(r.tip.begin(), r.tip.end(), byTime);
  std::stable_sort(r.object.begin(), r.object.end(), byTime);
  if (j.contains("wrench_valid") && j["wrench_valid"].is_boolean()) r.wrench_valid = j["wrench_valid"].get<bool>();
  if (j.contains("caveats") && j["caveats"].is_array())
    for (const auto& c : j["caveats"])
      if (c.is_string()) r.caveats.push_back(c.get<std::string>());
  return r;
}

PushRecord readPushRecord(const std::string& path) { return parsePushRecord(jsonread::readBounded(path), path); }

std::vector<std::string> listPushRecords(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(dir, "", "not a folder");
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_regular_file() && e.path().extension() == ".json") out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  if (out.empty()) throw InputError(dir, "", "no push files (*.json) in this folder");
  return out;
}

Pose2 poseAt(const PushRecord& r, double t) {
  const auto& o = r.object;
  if (t <= o.front().t) return o.front().pose;
  if (t >= o.back().t) return o.back().pose;
  auto it = std::upper_bound(o.begin(), o.end(), t, [](double x, const PushRecord::PoseSample& s) { return x < s.t; });
  const auto& b = *it;
  const auto& a = *(it - 1);
  const double w = b.t > a.t ? (t - a.t) / (b.t - a.t) : 0.0;
  return {a.pose.x + w * (b.pose.x - a.pose.x), a.pose.y + w * (b.pose.y - a.pose.y),
          a.pose.theta + w * (b.pose.theta - a.pose.theta)};
}

} // namespace lcnp
