#pragma once
// Replaying recorded real pushes through the simulator (§5.1's check of the model against the real
// rig): the recorded tip path is fed in from the recorded start pose, and the simulated object path is
// compared with the measured one. Also the calibration of the contact friction and the support model
// on a set of records.
#include "core/push/push_record.h"
#include "core/push/support.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace lcnp {

/// Calibrated on the 50 MIT pushes in shared/data/mit-push/train (grid search of calibrateReplay over
/// μ_c = 0.08…0.30 step 0.01 × factor 0.80…1.20 step 0.05, `lcnp replay-push DIR --calibrate`; checked
/// by tests/push/test_push_replay.cpp): the pusher–object friction μ_c and the support model — three
/// equal points on an equilateral triangle at this factor times the outline's radius of gyration
/// about its centroid, one vertex on the object's +y axis. On those files: median final position
/// error 1.68 mm (p90 8.4 mm), median final angle error 1.9° (the object following the tip: 35.6 mm).
constexpr double kCalibratedMuContact = 0.15;
constexpr double kCalibratedSupportRadiusFactor = 1.1;

enum class ReplaySupport { Triangle, Hull, Points };

struct ReplayOptions {
  double mu_contact = kCalibratedMuContact;
  ReplaySupport support = ReplaySupport::Triangle;
  double support_radius_factor = kCalibratedSupportRadiusFactor;  // Triangle: × radius of gyration
  SupportSet points;           // Points: object frame
  double pusher_radius = -1;   // < 0: the file's
  double step = 0.0005;        // integration step, metres of pusher travel
  double resample = 0.0005;    // the tip path is thinned to points this far apart (noise, repeats)
  bool shift_to_touch = true;  // shift the tip path along the initial contact normal so the disc starts touching
  // A probe disc that starts overlapping the outline (sub-millimetre tracking noise, or a shift to touch
  // one edge of a concave outline that leaves it in another) is moved out along the contact normal by up
  // to this much; a deeper overlap is refused with the depth and this tolerance in the message.
  double max_start_overlap = 0.001;  // metres
};

struct ReplayResult {
  std::string file, shape;
  Pose2 start, predicted_final, measured_final;  // table frame of the file
  double final_position_error_mm = 0, final_angle_error_deg = 0;
  double push_distance_mm = 0;
  double relative_position_error = 0;  // final position error / push distance
  double relative_angle_error_deg_per_cm = 0;
  double mean_position_error_mm = 0, max_position_error_mm = 0;  // along the way (at the tip samples used)
  double mean_angle_error_deg = 0;
  double tip_shift_mm = 0;     // how far the tip path was shifted to start touching
  double overlap_resolved_mm = 0;  // how far the probe was moved out of an initial overlap (0: none)
  bool slipped_off = false;    // in the simulation
  std::string mode;
  // The null model "the object follows the tip without turning".
  double follow_tip_position_error_mm = 0, follow_tip_angle_error_deg = 0;
};

/// The support set the options describe for an outline.
SupportSet replaySupport(const Loop& outline, const ReplayOptions& opt);

/// Replays one record. Throws InputError when it cannot be simulated (e.g. the probe too large).
ReplayResult replayPush(const PushRecord& rec, const ReplayOptions& opt = {});
/// One replay's figures as JSON (poses [x m, y m, θ deg]), as `lcnp replay-push --json` and Python give them.
nlohmann::json replayResultJson(const ReplayResult& r);

struct ErrorStats {
  int n = 0;
  double median_position_mm = 0, p90_position_mm = 0, median_angle_deg = 0, p90_angle_deg = 0;
};
ErrorStats errorStats(const std::vector<ReplayResult>& results);

/// Grid search of μ_c × support radius factor minimising the median final position error plus the
/// median final angle error scaled at 1 mm per degree, over the given records (Triangle support).
struct Calibration {
  double mu_contact = kCalibratedMuContact, support_radius_factor = kCalibratedSupportRadiusFactor;
  double score = 0;
};
Calibration calibrateReplay(const std::vector<PushRecord>& records, const std::vector<double>& mus,
                            const std::vector<double>& factors, const ReplayOptions& base = {});

} // namespace lcnp
