// Support files ({"points": [[x, y], ...], "weights": [...]}) into parseSupportText and makeSupport.
#include "fuzz_util.h"

#include "core/push/support.h"

#include <cmath>

using namespace lcnp;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  SupportModel m;
  if (!fuzz::onlyInputError([&] { m = parseSupportText(fuzz::text(data, size), "fuzz.json"); })) return 0;
  std::mt19937_64 rng(1);
  const Polygon square{{{-0.05, -0.05}, {0.05, -0.05}, {0.05, 0.05}, {-0.05, 0.05}}, {}};
  SupportSet s;
  fuzz::onlyInputError([&] { s = makeSupport(square, m, rng); });
  for (double w : s.weights) fuzz::mustHold(std::isfinite(w) && w >= 0, "a support weight is not finite or negative");
  return 0;
}
