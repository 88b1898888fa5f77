#pragma once
// Camera calibration: the homography between the table plane (metres, table frame, y up) and the
// image (pixels, column right, row down, origin at the top-left pixel's centre). The mirror of a
// camera looking up through the table is part of the homography, so nothing downstream knows of it.
#include "core/geom/polygon.h"

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace lcnp {

/// One marked point: where a known table point appears in the image.
struct CalibrationPoint {
  Vec2 table;      // metres
  Vec2 image;      // pixels
};

struct Calibration {
  cv::Matx33d table_to_image = cv::Matx33d::eye();  // homogeneous, metres → pixels
  cv::Matx33d image_to_table = cv::Matx33d::eye();
  int width = 512, height = 484;                    // image size the homography was made for
  std::vector<CalibrationPoint> points;             // the marks it was fitted from (may be empty)
  bool valid = false;
};

/// Fits the homography to four or more marks (cv::findHomography, least squares over all of them).
/// Throws InputError when there are fewer than four or they are degenerate (collinear).
Calibration fitCalibration(const std::vector<CalibrationPoint>& pts, int width, int height);
/// A calibration from a known table → image homography.
Calibration calibrationFromHomography(const cv::Matx33d& table_to_image, int width, int height);

Vec2 tableToImage(const Calibration& c, Vec2 table);
Vec2 imageToTable(const Calibration& c, Vec2 image);
/// d(image)/d(table) at a table point: pixels per metre, with the mirror in its sign.
cv::Matx22d tableToImageJacobian(const Calibration& c, Vec2 table);
/// True when the image is the table seen from below (orientation-reversing in display terms).
bool isMirrored(const Calibration& c);
/// Largest distance (metres) between a mark's table point and its image point mapped back.
double maxResidual(const Calibration& c);

/// A pose in the image: the reference point in pixels and θ counter-clockwise as the image is
/// displayed (the sense of cv::getRotationMatrix2D), radians.
struct ImagePose {
  double x = 0, y = 0, theta = 0;
};
/// Where an object at a table pose appears, for a model whose θ = 0 is the table's θ = 0.
ImagePose tableToImagePose(const Calibration& c, const Pose2& table);
Pose2 imageToTablePose(const Calibration& c, const ImagePose& img);

/// The scene file's "camera" object:
///   {"image_size": [w, h], "homography": [[...], [...], [...]] (table metres → image pixels),
///    "points": [{"table": [x, y], "image": [u, v]}, ...]}
/// with a homography, or four or more points (then fitted), or both (the homography wins).
/// Throws InputError with the JSON path under /camera.
Calibration parseCalibration(const std::string& json);
std::string calibrationToJson(const Calibration& c);

/// The synthetic camera under the table: `workspace` seen mirrored (table x to the left, y up the
/// image), `px_per_m` pixels per metre, centred in a width × height image; optionally turned by
/// `roll` radians and with a little perspective (`tilt`, dimensionless, 0 = none). Built from the
/// workspace corners through fitCalibration, as a user's marks would be.
Calibration syntheticCalibration(double xmin, double ymin, double xmax, double ymax, int width, int height,
                                 double px_per_m, double roll = 0.0, double tilt = 0.0);

/// Refines rough marks (e.g. clicks) to the centroid of the dark blob within `radius` pixels of each:
/// the image's calibration targets are dark discs on the bright table. Marks without a blob stay.
std::vector<Vec2> refineMarks(const cv::Mat& gray, const std::vector<Vec2>& rough, double radius);

} // namespace lcnp
