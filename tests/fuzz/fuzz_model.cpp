// Recognizer model files: a model image (PNG, one dark object on bright, core/vision/model.h) decoded
// as `lcnp locate --models` does and built into a model; any other input is read as a camera
// calibration file (parseCalibration, docs/vision.md). Images whose PNG header claims more than
// 4096 × 4096 pixels are skipped before decoding (OpenCV would allocate them; the product refuses
// them after decoding, at kMaxModelSide).
#include "fuzz_util.h"

#include "core/vision/calibration.h"
#include "core/vision/model.h"

#include <opencv2/imgcodecs.hpp>

#include <cstring>

using namespace lcnp;

namespace {
uint32_t be32(const uint8_t* p) { return uint32_t(p[0]) << 24 | uint32_t(p[1]) << 16 | uint32_t(p[2]) << 8 | p[3]; }
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const uint8_t kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (size >= 24 && std::memcmp(data, kPng, 8) == 0) {
    if (be32(data + 16) > 4096 || be32(data + 20) > 4096) return -1;
    cv::Mat img;
    try {
      img = cv::imdecode(std::vector<uint8_t>(data, data + size), cv::IMREAD_GRAYSCALE);
    } catch (const cv::Exception&) {
      return 0;  // OpenCV's own refusal (the product turns an empty image into InputError)
    }
    if (img.empty()) return 0;
    fuzz::onlyInputError([&] { (void)buildModel(img, "fuzz"); });
    return 0;
  }
  fuzz::onlyInputError([&] { (void)parseCalibration(fuzz::text(data, size)); });
  return 0;
}
