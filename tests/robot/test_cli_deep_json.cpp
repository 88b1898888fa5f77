// `lcnp` and `lcnp-rig --scene` on a 100 KB scene file nesting 50,000 levels (issue 20): both
// crashed (the document was copied recursively); both now exit 2 naming the file, the JSON path and
// the reason. So do a 100 MB file and a scene with a million vertices, quickly.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#if defined(LCNP_RIG) && defined(LCNP_CLI)

namespace {

struct Outcome {
  int code = -1;
  std::string out;
  double seconds = 0;
};

std::string temp(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("lcnp-deep-" + std::to_string(::getpid()) + "-" + name)).string();
}

// Runs a command line (no shell metacharacters in our arguments) with stdout and stderr captured.
Outcome run(const std::string& cmd) {
  const std::string out = temp("out.txt");
  auto t0 = std::chrono::steady_clock::now();
  const int st = std::system((cmd + " >" + out + " 2>&1 </dev/null").c_str());
  Outcome r;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  std::ifstream in(out);
  std::stringstream ss;
  ss << in.rdbuf();
  r.out = ss.str();
  return r;
}

std::string writeFile(const std::string& name, const std::string& text) {
  const std::string p = temp(name);
  std::ofstream(p) << text;
  return p;
}

} // namespace

TEST(CliDeepJson, FiftyThousandLevelsExitTwoInLcnpAndLcnpRig) {
  const std::string deep =
      writeFile("deep.json", "{\"format\": \"lcnp-scene/1\", \"camera\": " + std::string(50000, '[') +
                                 std::string(50000, ']') + "}");
  for (const std::string& cmd : {std::string(LCNP_CLI) + " cspace " + deep, std::string(LCNP_CLI) + " plan " + deep,
                                 std::string(LCNP_RIG) + " --port 0 --scene " + deep}) {
    Outcome r = run(cmd);
    EXPECT_EQ(r.code, 2) << cmd << "\n" << r.out;
    EXPECT_NE(r.out.find(deep), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("/camera/0/0"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("deeper than 64 levels"), std::string::npos) << r.out;
  }
  std::filesystem::remove(deep);
}

TEST(CliDeepJson, AHundredMegabytesAndAMillionVerticesExitTwoQuickly) {
  const std::string big = temp("big.json");
  {
    std::ofstream out(big);
    out << "{\"obstacles\": [";
    const std::string chunk(1 << 20, ' ');
    for (int i = 0; i < 100; ++i) out << chunk;
    out << "]}";
  }
  Outcome r = run(std::string(LCNP_CLI) + " cspace " + big);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("larger than"), std::string::npos) << r.out;
  EXPECT_LT(r.seconds, 5.0);
  std::filesystem::remove(big);

  std::string pts;
  for (int i = 0; i < 1000000; ++i) pts += (i ? ",[" : "[") + std::to_string(i % 10) + ",0]";
  const std::string million = writeFile(
      "million.json", R"({"format": "lcnp-scene/1", "workspace": [0, 0, 1, 1], "obstacles": [{"id": "o", "polygon": {"outer": [)" +
                          pts + "]}}]}");
  r = run(std::string(LCNP_CLI) + " cspace " + million);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("/obstacles/0/polygon/outer"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("more than the 100000 accepted"), std::string::npos) << r.out;
  EXPECT_LT(r.seconds, 10.0);
  std::filesystem::remove(million);
}

#endif
