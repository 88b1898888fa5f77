#pragma once
// The final-round choice shared by the improvement loops (improve.cpp: ways 1 and 2;
// improve_local.cpp: ways 3 and 4).
#include "core/exec/improve.h"

#include <vector>

namespace lcnp {

/// Index of the best verified round: round 0 unless a later one beats the best so far (betterRound).
size_t bestRound(const std::vector<ImproveRound>& rounds, double significance);

} // namespace lcnp
