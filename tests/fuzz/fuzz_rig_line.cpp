// Rig protocol lines (docs/rig-protocol.md), as either side's RigLink reads them: the input split at
// newlines, each line into parseRigLine. A line that parses must encode and parse back to the same
// type; a refused one must make an error reply that encodes and parses back (both sides send one);
// a frame's data goes through base64Decode and, for PNG, OpenCV's decoder, as the engine side does.
#include "fuzz_util.h"

#include "core/robot/rig_protocol.h"

#include <opencv2/imgcodecs.hpp>

using namespace lcnp;

namespace {

void oneLine(const std::string& line) {
  RigMessage m;
  try {
    m = parseRigLine(line);
  } catch (const InputError& e) {
    const std::string reply = encodeRigLine(RigError{e.what()});
    if (!fuzz::onlyInputError([&] { m = parseRigLine(reply); })) fuzz::finding("an error reply does not parse: " + reply);
    return;
  } catch (const std::exception& e) {
    fuzz::finding(std::string("parseRigLine threw: ") + e.what());
  }
  const std::string again = encodeRigLine(m);
  RigMessage back;
  if (!fuzz::onlyInputError([&] { back = parseRigLine(again); })) fuzz::finding("a parsed line does not parse again: " + again);
  fuzz::mustHold(back.index() == m.index(), "the round trip changed the message type: " + again);
  if (auto f = std::get_if<RigFrame>(&m)) {
    std::vector<uint8_t> bytes;
    if (!fuzz::onlyInputError([&] { bytes = base64Decode(f->data); })) return;
    if (f->encoding == "png" && !bytes.empty() && bytes.size() < (1u << 16)) (void)cv::imdecode(bytes, cv::IMREAD_GRAYSCALE);
  }
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string in = fuzz::text(data, size);
  size_t at = 0;
  while (at <= in.size()) {
    size_t nl = in.find('\n', at);
    if (nl == std::string::npos) nl = in.size();
    std::string line = in.substr(at, nl - at);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!line.empty()) oneLine(line);
    at = nl + 1;
  }
  return 0;
}
