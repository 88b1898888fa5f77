// Car scene JSON (docs/car.md) into parseCarSceneText; a car scene that parses survives its round trip.
#include "fuzz_util.h"

#include "core/car/car_scene.h"

using namespace lcnp;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  CarScene s;
  if (!fuzz::onlyInputError([&] { s = parseCarSceneText(fuzz::text(data, size), "fuzz.json"); })) return 0;
  const std::string again = carSceneToJson(s).dump();
  if (!fuzz::onlyInputError([&] { parseCarSceneText(again, "again.json"); })) fuzz::finding("a parsed car scene does not parse again: " + again);
  return 0;
}
