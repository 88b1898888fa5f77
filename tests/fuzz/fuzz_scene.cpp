// Scene JSON (docs/scene-format.md) into parseSceneText; a scene that parses must survive its own
// round trip (sceneToJson → parseSceneText).
#include "fuzz_util.h"

#include "core/scene/scene_io.h"

using namespace lcnp;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Scene s;
  if (!fuzz::onlyInputError([&] { s = parseSceneText(fuzz::text(data, size), "fuzz.json"); })) return 0;
  const std::string again = sceneToJson(s).dump();
  if (!fuzz::onlyInputError([&] { parseSceneText(again, "again.json"); })) fuzz::finding("a parsed scene does not parse again: " + again);
  return 0;
}
