#pragma once
// Numbers for people, as the browser's format.js: angles folded into [0, 360) with no "−0", counts
// with the right plural, ages without the rig client's "no heartbeat yet" sentinel (1e9 ms).
#include <string>

namespace lcnp {

/// "12.5°": `deg` folded into [0, 360) and rounded to `digits`; never "-0.0°" or "360.0°".
std::string degText(double deg, int digits = 1);
/// "-12.5°": a signed difference folded into (-180, 180]; never "-0.0°".
std::string degDeltaText(double deg, int digits = 1);
/// "1 reversal", "3 reversals".
std::string countText(long n, const std::string& word, const std::string& plural = "");
/// "12 ms"; "none yet" for the "nothing seen yet" sentinel (≥ 1e8 ms) or a negative value.
std::string agoText(double ms);

} // namespace lcnp
