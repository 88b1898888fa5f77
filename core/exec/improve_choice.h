#pragma once
// What the improvement loops share (improve.cpp: ways 1 and 2; improve_local.cpp: ways 3 and 4):
// the verification options of a round, a verified round's record, the final-round choice.
#include "core/exec/improve.h"

#include <vector>

namespace lcnp {

/// The rounds' verification: opt.seeds seeds from opt.first_seed (the same every round), opt.rule.
VerifyOptions roundVerifyOptions(const ImproveOptions& opt);

/// A verified round: its path, trouble segments, length (d_max for θ), rates and segments.
ImproveRound verifiedRound(int round, PlannedPath path, VerifyReport v, double d_max);

/// Index of the best verified round: round 0 unless a later one beats the best so far (betterRound).
size_t bestRound(const std::vector<ImproveRound>& rounds, double significance);

} // namespace lcnp
