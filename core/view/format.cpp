#include "core/view/format.h"

#include <cmath>
#include <cstdio>

namespace lcnp {
namespace {
std::string fixed(double v, int digits) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  std::string s = b;
  if (std::strtod(b, nullptr) == 0.0 && !s.empty() && s[0] == '-') s.erase(0, 1);  // a rounded -0
  return s;
}
} // namespace

std::string degText(double deg, int digits) {
  if (!std::isfinite(deg)) return "?°";
  double a = std::fmod(std::fmod(deg, 360.0) + 360.0, 360.0);
  const double unit = std::pow(10.0, -digits);
  if (a >= 360.0 - unit / 2) a = 0;  // 359.97 rounds to 360.0: that is 0
  return fixed(a, digits) + "°";
}

std::string degDeltaText(double deg, int digits) {
  if (!std::isfinite(deg)) return "?°";
  double a = std::fmod(std::fmod(deg, 360.0) + 540.0, 360.0) - 180.0;
  const double unit = std::pow(10.0, -digits);
  if (a <= -180.0 + unit / 2) a = 180.0;
  return fixed(a, digits) + "°";
}

std::string countText(long n, const std::string& word, const std::string& plural) {
  return std::to_string(n) + " " + (n == 1 ? word : plural.empty() ? word + "s" : plural);
}

std::string agoText(double ms) {
  if (!std::isfinite(ms) || ms < 0 || ms >= 1e8) return "none yet";
  return fixed(ms, 0) + " ms";
}

} // namespace lcnp
