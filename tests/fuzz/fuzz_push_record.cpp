// Recorded pushes (the MIT push dataset JSON, shared/data/mit-push) into parsePushRecord; a record
// that parses can be sampled at any time in its span.
#include "fuzz_util.h"

#include "core/push/push_record.h"

#include <cmath>

using namespace lcnp;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  PushRecord r;
  if (!fuzz::onlyInputError([&] { r = parsePushRecord(fuzz::text(data, size), "fuzz.json"); })) return 0;
  fuzz::onlyInputError([&] {
    for (double t : {-1.0, 0.0, 0.5, 1e3}) (void)poseAt(r, t);
  });
  return 0;
}
