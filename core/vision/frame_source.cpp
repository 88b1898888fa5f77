#include "core/vision/frame_source.h"
#include "core/util/error.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <filesystem>

namespace lcnp {

namespace fs = std::filesystem;

static int64_t nowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

static cv::Mat toGray(const cv::Mat& m) {
  cv::Mat g;
  if (m.channels() == 3) cv::cvtColor(m, g, cv::COLOR_BGR2GRAY);
  else if (m.channels() == 4) cv::cvtColor(m, g, cv::COLOR_BGRA2GRAY);
  else g = m;
  if (g.depth() != CV_8U) {
    g.convertTo(g, CV_8U, g.depth() == CV_16U ? 1.0 / 256.0 : 1.0);
  }
  return g;
}

cv::Mat readGrayImage(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError(path, "", "no such image file");
  cv::Mat m = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (m.empty()) throw InputError(path, "", "cannot read the image (not an image, or a format OpenCV cannot decode)");
  return toGray(m);
}

VideoSource::VideoSource(const std::string& what) : name_(what) {
  bool isIndex = !what.empty() && std::all_of(what.begin(), what.end(), [](char c) { return std::isdigit((unsigned char)c); });
  std::error_code ec;
  if (!isIndex && !fs::exists(what, ec)) throw InputError(what, "", "no such camera device or video file");
  bool ok = isIndex ? cap_.open(std::stoi(what), cv::CAP_V4L2) : cap_.open(what);
  if (!ok || !cap_.isOpened()) throw InputError(what, "", "cannot open the camera device or video file");
  t0_ = nowNs();
}

bool VideoSource::next(Frame& out) {
  cv::Mat m;
  if (!cap_.read(m) || m.empty()) return false;
  out.image = toGray(m);
  double posMs = cap_.get(cv::CAP_PROP_POS_MSEC);
  out.timestamp = posMs > 0 ? posMs / 1000.0 : (nowNs() - t0_) * 1e-9;
  out.index = index_++;
  out.truth.reset();
  return true;
}

FolderSource::FolderSource(const std::string& dir) : dir_(dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(dir, "", "no such folder");
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    static const std::vector<std::string> ok{".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".pgm", ".ppm"};
    if (e.is_regular_file() && std::find(ok.begin(), ok.end(), ext) != ok.end()) files_.push_back(e.path().string());
  }
  std::sort(files_.begin(), files_.end());
  if (files_.empty()) throw InputError(dir, "", "the folder holds no image");
}

bool FolderSource::next(Frame& out) {
  if (pos_ >= files_.size()) return false;
  out.image = readGrayImage(files_[pos_]);
  out.index = long(pos_);
  out.timestamp = double(pos_);
  out.truth.reset();
  ++pos_;
  return true;
}

std::unique_ptr<FrameSource> openFrameSource(const std::string& spec) {
  std::error_code ec;
  if (spec.empty()) throw InputError("", "", "empty camera source (a folder, a video file or a device such as 0)");
  if (fs::is_directory(spec, ec)) return std::make_unique<FolderSource>(spec);
  return std::make_unique<VideoSource>(spec);
}

SyntheticSource::SyntheticSource(Scene scene, SyntheticCamera cam, std::vector<PlacedObject> poses, uint64_t seed, double fps)
    : scene_(std::move(scene)), cam_(std::move(cam)), poses_(std::move(poses)), seed_(seed), fps_(fps) {}

bool SyntheticSource::next(Frame& out) {
  out.image = renderFrame(cam_, scene_, poses_, seed_ * 1000003ULL + uint64_t(index_) + 1);
  out.index = index_;
  out.timestamp = index_ / fps_;
  out.truth = FrameTruth{poses_};
  ++index_;
  return true;
}

} // namespace lcnp
