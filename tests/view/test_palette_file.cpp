// web/static/palette.json is the browser's copy of the one palette (core/view): generated, never
// edited by hand. This test fails when the two differ; run it with LCNP_WRITE_PALETTE=1 to write it.
#include "core/view/car_palette.h"
#include "core/view/view_json.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

namespace lcnp {
namespace {

const std::string kFile = std::string(LCNP_TEST_ASSETS) + "/../web/static/palette.json";

TEST(Palette, WebFileIsGeneratedFromCoreView) {
  const std::string want = webPaletteJson().dump(1) + "\n";
  if (const char* w = std::getenv("LCNP_WRITE_PALETTE"); w && std::string(w) == "1") {
    std::ofstream(kFile) << want;
  }
  std::ifstream in(kFile);
  ASSERT_TRUE(in) << kFile << " is missing: LCNP_WRITE_PALETTE=1 build/tests/test_view --gtest_filter=Palette.*";
  std::stringstream got;
  got << in.rdbuf();
  EXPECT_EQ(got.str(), want) << kFile << " differs from core/view's palette: regenerate it with\n"
                             << "  LCNP_WRITE_PALETTE=1 build/tests/test_view --gtest_filter=Palette.*";
}

TEST(Palette, CarColoursAreOneSetWithTheRoles) {
  const nlohmann::json j = webPaletteJson();
  EXPECT_EQ(j["car"]["forward"], colourHex(carpal::kForward));
  EXPECT_EQ(j["car"]["backward"], colourHex(carpal::kBackward));
  EXPECT_NE(j["car"]["forward"], j["car"]["backward"]);
  EXPECT_EQ(j["roles"]["obstacle"], colourHex(roleColour(Role::Obstacle)));
}

} // namespace
} // namespace lcnp
