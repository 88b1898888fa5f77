#pragma once
// A recorded real push in the MIT push dataset's JSON form (shared/data/mit-push/train/README.md):
// the probe-tip path and the object's measured pose in the table frame, the object's outline in its
// own frame. Any file in that format works; the shape comes from the file's outline.
#include "core/geom/polygon.h"

#include <string>
#include <vector>

namespace lcnp {

struct PushRecord {
  std::string file;      // where it was read from (for messages)
  std::string shape;     // e.g. "rect1" (informational)
  std::string surface;
  double pusher_radius = 0;  // metres (round probe)
  Loop outline;              // object frame, CCW
  struct TipSample {
    double t;
    Vec2 p;
  };
  struct PoseSample {
    double t;
    Pose2 pose;  // theta unwrapped, radians
  };
  std::vector<TipSample> tip;
  std::vector<PoseSample> object;
  bool wrench_valid = false;
  std::vector<std::string> caveats;
};

/// Reads one push file. Throws InputError(file, JSON pointer, reason) on a malformed file.
PushRecord readPushRecord(const std::string& path);
/// Parses the text of a push file (`file` labels errors).
PushRecord parsePushRecord(const std::string& text, const std::string& file);
/// The push files (*.json other than a summary) of a folder, sorted; InputError when there are none.
std::vector<std::string> listPushRecords(const std::string& dir);

/// The object's pose at time t, interpolated linearly between samples (clamped at the ends).
Pose2 poseAt(const PushRecord& r, double t);

} // namespace lcnp
