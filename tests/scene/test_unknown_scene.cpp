// An unknown scene name: both libraries listed and the nearest name suggested (issue 17).
#include "core/scene/scene_io.h"
#include "core/util/error.h"

#include <gtest/gtest.h>

namespace lcnp {
namespace {

std::string reasonFor(const std::string& arg) {
  try {
    resolveScenePath(arg);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(UnknownScene, SuggestsTheNearestNameAndListsCarScenesToo) {
  const std::string r = reasonFor("peg_in_hole");
  EXPECT_NE(r.find("did you mean 'peg-in-hole'?"), std::string::npos) << r;
  EXPECT_NE(r.find("car scenes: "), std::string::npos) << r;
  EXPECT_NE(r.find("parallel-park"), std::string::npos) << r;
  EXPECT_NE(reasonFor("Parallel_Park").find("did you mean 'parallel-park'?"), std::string::npos);
}

TEST(UnknownScene, NoSuggestionForANameFarFromEveryScene) {
  const std::string r = reasonFor("zzzzzzzzzzzz");
  EXPECT_EQ(r.find("did you mean"), std::string::npos) << r;
  EXPECT_NE(r.find("pushing scenes: "), std::string::npos) << r;
}

} // namespace
} // namespace lcnp
