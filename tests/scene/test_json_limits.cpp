// The JSON caps of core/scene/json_read.h (issue 20): nesting deeper than 64 levels and texts above
// 16 MiB are InputErrors with the file, the JSON path and the reason — found without recursion, so
// 100,000 levels and a 100 MB file are refused quickly and without a memory blow-up — and every
// message is valid UTF-8 even when the input is not.
#include "core/scene/json_read.h"
#include "core/scene/scene_io.h"

#include <gtest/gtest.h>

#include <sys/resource.h>
#include <unistd.h>

#include <ctime>
#include <filesystem>
#include <fstream>

using namespace lcnp;
using nlohmann::json;

namespace {

std::string nested(size_t levels) { return std::string(levels, '[') + std::string(levels, ']'); }

InputError refusal(const std::string& text, const std::string& file = "f.json") {
  try {
    jsonread::parseText(text, file);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted: " << text.substr(0, 80);
  return InputError("", "", "");
}

// CPU seconds of this thread: "refused at once" is about the work the parser does, and wall time on a
// shared 2-core machine under a parallel build measures the neighbours too.
double seconds(const std::function<void()>& f) {
  timespec t0{}, t1{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t0);
  f();
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t1);
  return double(t1.tv_sec - t0.tv_sec) + 1e-9 * double(t1.tv_nsec - t0.tv_nsec);
}

long maxRssMb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024;
}

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("lcnp-json-" + std::to_string(::getpid()) + "-" + name)).string();
}

} // namespace

TEST(JsonLimits, SixtyFourLevelsParseAndSixtyFiveAreRefusedWithThePath) {
  EXPECT_NO_THROW(jsonread::parseText(nested(64), "f.json"));
  EXPECT_NO_THROW(jsonread::parseText("{\"a\": " + nested(63) + "}", "f.json"));
  InputError e = refusal("{\"a\": [1, {\"b~/\": " + nested(70) + "}]}");
  EXPECT_EQ(e.file, "f.json");
  EXPECT_EQ(e.json_path.rfind("/a/1/b~0~1/0/0", 0), 0u) << e.json_path;
  EXPECT_NE(e.reason.find("deeper than 64 levels"), std::string::npos) << e.reason;
}

TEST(JsonLimits, AHundredThousandLevelsAreRefusedQuickly) {
  for (const std::string& text : {nested(100000), std::string(100000, '[') /* unclosed */,
                                  [] {
                                    std::string s;
                                    for (int i = 0; i < 100000; ++i) s += "{\"a\":";
                                    return s + "1" + std::string(100000, '}');
                                  }()}) {
    double s = seconds([&] { refusal(text); });
    EXPECT_LT(s, 1.0);
  }
}

TEST(JsonLimits, TextsAboveTheSizeCapAreRefusedBeforeParsing) {
  std::string big(jsonread::kMaxJsonBytes + 1, ' ');
  InputError e = refusal(big);
  EXPECT_NE(e.reason.find("more than the 16777216 bytes"), std::string::npos) << e.reason;
}

TEST(JsonLimits, AHundredMegabyteFileIsRefusedWithoutReadingItAll) {
  const std::string path = tempPath("big.json");
  {
    std::ofstream out(path, std::ios::binary);
    out << "[";
    std::string chunk;
    for (int i = 0; i < 10000; ++i) chunk += "[0.1, 0.2], ";
    for (size_t written = 0; written < (size_t(100) << 20); written += chunk.size()) out << chunk;
    out << "[0, 0]]";
  }
  const long before = maxRssMb();
  double s = seconds([&] {
    try {
      loadScene(path);
      ADD_FAILURE() << "loaded";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file, path);
      EXPECT_NE(e.reason.find("larger than"), std::string::npos) << e.reason;
    }
  });
  EXPECT_LT(s, 2.0);
  EXPECT_LT(maxRssMb() - before, 200) << "read at most the cap, no DOM of 100 MB";
  std::filesystem::remove(path);
  // A device that never ends is refused the same way.
  EXPECT_THROW(jsonread::parseFile("/dev/zero"), InputError);
}

TEST(JsonLimits, ASceneFileOfFiftyThousandLevelsIsAnInputError) {
  const std::string path = tempPath("deep.json");
  {
    std::ofstream out(path);
    out << "{\"format\": \"lcnp-scene/1\", \"camera\": " << nested(50000) << "}";
  }
  try {
    loadScene(path);
    ADD_FAILURE() << "loaded";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file, path);
    EXPECT_EQ(e.json_path.rfind("/camera/0/0", 0), 0u) << e.json_path;
  }
  std::filesystem::remove(path);
}

TEST(JsonLimits, MessagesAreValidUtf8WhateverTheInput) {
  for (const std::string& text : {std::string("\"ok\xc3\""), std::string("{\"k\xff\xfe\": 1}"), std::string("[1, \x01]"),
                                  std::string("\"\xed\xa0\x80\""), std::string("[1e999]")}) {
    InputError e = refusal(text);
    const json j = {{"error", e.what()}};
    EXPECT_NO_THROW(j.dump()) << e.what();  // dump() throws type_error 316 on invalid UTF-8
  }
  EXPECT_EQ(jsonread::printable("a\xc3"), "a\\xc3");
  EXPECT_EQ(jsonread::printable("\xc3\xa9t\xc3\xa9"), "\xc3\xa9t\xc3\xa9");  // "été" is kept
  EXPECT_EQ(jsonread::printable("\xf0\x9f\x98\x80\n"), "\xf0\x9f\x98\x80\\x0a");
  EXPECT_EQ(jsonread::dumpSafe(json("x\xc3")), "\"x\xef\xbf\xbd\"");
}

TEST(JsonLimits, ASceneWithAMillionVerticesIsRefusedAtOnce) {
  std::string pts;
  for (int i = 0; i < 1000000; ++i) pts += (i ? ",[" : "[") + std::to_string(i % 7) + ",1]";
  const std::string text = R"({"format": "lcnp-scene/1", "workspace": [0, 0, 1, 1], "obstacles": [{"id": "o", "polygon": {"outer": [)" +
                           pts + "]}}]}";
  double s = seconds([&] {
    try {
      parseSceneText(text, "million.json");
      ADD_FAILURE() << "parsed";
    } catch (const InputError& e) {
      EXPECT_EQ(e.json_path, "/obstacles/0/polygon/outer");
      EXPECT_NE(e.reason.find("more than the 100000 accepted"), std::string::npos) << e.reason;
    }
  });
  EXPECT_LT(s, 3.0);
}
