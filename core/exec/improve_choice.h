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

/// Picks the final round (bestRound) into rep and, with opt.holdout_seeds, verifies round 0 and the
/// final round on the seeds after the rounds' own: `verifyRound(round, options, first)` runs one of
/// them as its loop does (with or without marks, on its grid; `first` for round 0's hold-out run). Returns the final round's index.
template <class VerifyRound>
size_t chooseFinalRound(ImproveReport& rep, const ImproveOptions& opt, const VerifyOptions& vo, VerifyRound verifyRound) {
  const size_t b = bestRound(rep.rounds, opt.significance);
  rep.final_round = rep.rounds[b].round;
  rep.final_path = rep.rounds[b].path;
  if (opt.holdout_seeds > 0 && !opt.cancel.cancelled()) {
    VerifyOptions ho = vo;
    ho.first_seed = opt.first_seed + uint64_t(opt.seeds);
    ho.seeds = opt.holdout_seeds;
    rep.holdout.seeds = opt.holdout_seeds;
    rep.holdout.first = verifyRound(rep.rounds[0], ho, true);
    rep.holdout.final = verifyRound(rep.rounds[b], ho, false);
  }
  return b;
}

} // namespace lcnp
