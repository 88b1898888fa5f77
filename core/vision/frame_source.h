#pragma once
// Where frames come from: a camera device or video file, a folder of images, or the synthetic
// camera rendering a scene (whose frames carry the exact poses, so tests know the truth).
#include "core/vision/synthetic.h"

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace lcnp {

/// The true table poses of the objects in a synthetic frame.
struct FrameTruth {
  std::vector<PlacedObject> objects;
};

struct Frame {
  cv::Mat image;        // CV_8U grey
  double timestamp = 0; // seconds since the source opened (or the video's position)
  long index = 0;       // 0, 1, 2, ...
  std::optional<FrameTruth> truth;
};

class FrameSource {
public:
  virtual ~FrameSource() = default;
  /// The next frame into `out`; false when the source has no more (end of file or folder).
  virtual bool next(Frame& out) = 0;
  virtual std::string describe() const = 0;
};

/// A V4L2 device ("/dev/video0" or "0") or a video file, through cv::VideoCapture.
/// Throws InputError when it cannot be opened.
class VideoSource : public FrameSource {
public:
  explicit VideoSource(const std::string& device_or_file);
  bool next(Frame& out) override;
  std::string describe() const override { return name_; }
private:
  std::string name_;
  cv::VideoCapture cap_;
  long index_ = 0;
  int64_t t0_ = 0;
};

/// The images of a folder (png, jpg, jpeg, bmp, tif, tiff, pgm, ppm), in file-name order.
/// Throws InputError when the folder is missing or holds no image; an unreadable file too, on next().
class FolderSource : public FrameSource {
public:
  explicit FolderSource(const std::string& dir);
  bool next(Frame& out) override;
  std::string describe() const override { return dir_; }
  const std::vector<std::string>& files() const { return files_; }
private:
  std::string dir_;
  std::vector<std::string> files_;
  size_t pos_ = 0;
};

/// Renders the scene with the objects at the poses last set; each frame gets fresh noise.
class SyntheticSource : public FrameSource {
public:
  SyntheticSource(Scene scene, SyntheticCamera cam, std::vector<PlacedObject> poses, uint64_t seed = 1,
                  double fps = 30.0);
  /// Moves the objects (e.g. after a simulated push); the next frame shows them there.
  void setPoses(std::vector<PlacedObject> poses) { poses_ = std::move(poses); }
  bool next(Frame& out) override;
  std::string describe() const override { return "synthetic:" + scene_.name; }
  const SyntheticCamera& camera() const { return cam_; }
  const Scene& scene() const { return scene_; }
private:
  Scene scene_;
  SyntheticCamera cam_;
  std::vector<PlacedObject> poses_;
  uint64_t seed_;
  double fps_;
  long index_ = 0;
};

/// A source from a spec: a folder → FolderSource; a device index ("0"), a device path or a video
/// file → VideoSource. Throws InputError when nothing can be opened.
std::unique_ptr<FrameSource> openFrameSource(const std::string& spec);

/// Reads an image file as grey. Throws InputError when missing or unreadable.
cv::Mat readGrayImage(const std::string& path);

} // namespace lcnp
