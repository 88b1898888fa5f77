// Run-log records found by the fuzz target (tests/fuzz/corpus/runlog/regress-*): an int field holding
// a float too large for int (1e308) was cast to int, undefined behaviour; now an InputError naming it.
#include "core/exec/runlog.h"
#include "core/util/error.h"

#include <gtest/gtest.h>

using namespace lcnp;

TEST(RunLogFuzzRegress, IntFieldsOutOfIntRangeAreInputErrors) {
  const std::string base =
      R"({"action":3,"cell":CELL,"context":0,"controller":0,"cycle":1,"outcome":"push","segment":0,"sensed":{"theta_deg":0,"x":0.1,"y":0.1},"t":0.1,"target":{"theta_deg":0,"x":0.3,"y":0.1}})";
  auto with = [&](const std::string& cell) { return std::string(base).replace(base.find("CELL"), 4, cell); };
  EXPECT_EQ(parseJsonLines(with("[1,2,3]"), "f.jsonl").at(0).cell.k, 3);
  for (const char* bad : {"[1e308,0,0]", "[0,4294967296,0]", "[0,0,18446744073709551615]", "[0.5,0,0]", "[-1e10,0,0]"}) {
    try {
      parseJsonLines(with(bad), "f.jsonl");
      ADD_FAILURE() << bad << " parsed";
    } catch (const InputError& e) {
      EXPECT_NE(e.json_path.find("line 1/cell/"), std::string::npos) << e.what();
    }
  }
}
