#pragma once
// Run logs as JSON Lines: one record per sense–context–act cycle, readable back for replay and diffs.
#include "core/cspace/grid.h"
#include "core/push/push.h"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace lcnp {

/// Largest run log read (bytes): a real run writes a few hundred kilobytes.
constexpr size_t kMaxRunLogBytes = size_t(64) << 20;

struct LogRecord {
  int cycle = 0;
  double t = 0;                      // seconds since the run started
  int plan = 0;                      // replans so far
  int segment = 0;
  Pose2 target;                      // the waypoint x_{i+1} aimed at
  std::optional<Pose2> true_pose;    // before the action (when the world knows it)
  Pose2 sensed;                      // the estimate used
  Cell cell;                         // the (nearest free) cell of the estimate
  int context = -1;
  int possible_contexts = 0;         // contexts the region about the estimate meets (> 1: ambiguous, §1.2.4)
  int controller = -1;               // controller id, -1 when none was used
  int entry = -1;                    // table entry chosen, -1 = null action
  int action = -1;                   // action-set index
  std::optional<PushAction> push;    // table frame, as commanded
  std::string outcome;               // "push", "segment", "success", "stuck", "replan", "fail", …
  std::string note;                  // details (failure reason, replan cause)
};

nlohmann::json toJson(const LogRecord& r);
/// Throws InputError(file, "line N", reason) on a malformed record.
LogRecord logRecordFromJson(const nlohmann::json& j, const std::string& file = "", int line = 0);
/// One JSON object per line; a non-null `header` (e.g. {"profile": …, "changes": {…}}) is written first as
/// {"header": …}, a line the readers skip.
std::string toJsonLines(const std::vector<LogRecord>& records, const nlohmann::json& header = nullptr);
std::vector<LogRecord> parseJsonLines(const std::string& text, const std::string& file = "");
/// The {"header": …} line's value of a run log's text (null when it has none).
nlohmann::json runLogHeader(const std::string& text);
void writeRunLog(const std::string& path, const std::vector<LogRecord>& records, const nlohmann::json& header = nullptr);
std::vector<LogRecord> readRunLog(const std::string& path);

} // namespace lcnp
