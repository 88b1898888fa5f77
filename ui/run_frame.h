#pragma once
// What the run overlay, the context panel and the metrics plots show, taken either from the live
// Session snapshot or from one record of a run log being replayed (so the views draw both alike).
#include "core/exec/runlog.h"
#include "core/plan/planner.h"
#include "core/session/snapshot.h"

#include <optional>
#include <string>
#include <vector>

namespace lcnp::ui {

struct RunFrame {
  bool has = false;     // a run (or a replayed record) to draw
  bool replay = false;  // from a run log, not the live run
  int record = -1;      // index of the replayed record
  int cycle = 0, segment = 0, context = -1, controller = -1, pushes = 0;
  Pose2 target, sensed;
  std::optional<Pose2> true_pose;
  Cell cell;
  std::optional<PushAction> push;
  std::string outcome, note;
  std::vector<Pose2> trail, sensed_trail;  // up to this state
  /// The pose to draw the object at (the true pose when known).
  Pose2 pose() const { return true_pose.value_or(sensed); }
};

/// The live run of a snapshot (has = false when there is none).
RunFrame liveFrame(const Snapshot& s);
/// Record `index` of a log (clamped), with the trail of the records up to it.
RunFrame replayFrame(const std::vector<LogRecord>& log, int index);

/// Series over a run log, one value per record, for the metrics plots.
struct RunSeries {
  std::vector<float> pushes;         // cumulative pushes up to and including the record
  std::vector<float> goal_mm;        // distance of the pose from the goal position, mm
  std::vector<float> deviation_mm;   // normalized distance from the record's path segment (x, y, d_max·θ), mm
  bool deviation_from_path = false;  // false: distance to the record's target (no path to measure against)
};
/// `path` (may be null) gives the segments the records' `segment` indices refer to.
RunSeries runSeries(const std::vector<LogRecord>& log, const Pose2& goal, const PlannedPath* path, double d_max);

} // namespace lcnp::ui
