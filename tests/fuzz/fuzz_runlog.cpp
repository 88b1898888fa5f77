// Run logs (JSON Lines, core/exec/runlog.h) into parseJsonLines; records that parse survive their round trip.
#include "fuzz_util.h"

#include "core/exec/runlog.h"

using namespace lcnp;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::vector<LogRecord> recs;
  if (!fuzz::onlyInputError([&] { recs = parseJsonLines(fuzz::text(data, size), "fuzz.jsonl"); })) return 0;
  const std::string again = toJsonLines(recs);
  std::vector<LogRecord> back;
  if (!fuzz::onlyInputError([&] { back = parseJsonLines(again, "again.jsonl"); })) fuzz::finding("a parsed log does not parse again");
  fuzz::mustHold(back.size() == recs.size(), "the round trip changed the record count");
  return 0;
}
