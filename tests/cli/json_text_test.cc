// The JSON strings and numbers every --json output is made of (runtime/export/json_text.h),
// read back by a real JSON parser. Found by adversarial testing: file names that are not UTF-8
// or hold a quote made `inspect --json`, `convert rig --json` and `data synth --json` invalid.
#include "runtime/export/json_text.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

namespace t2mx::exporter {
namespace {

// Parses `"..."` strictly; the decoded string, or a test failure.
std::string parse_string(const std::string& literal) {
  nlohmann::json j = nlohmann::json::parse(literal, nullptr, /*allow_exceptions=*/false);
  EXPECT_TRUE(j.is_string()) << literal;
  return j.is_string() ? j.get<std::string>() : std::string();
}

TEST(JsonText, WellFormedUtf8AndEscapesRoundTripExactly) {
  const std::string names[] = {"plain.t2mx", "with \"quotes\" and \\back\\slashes",
                               "tab\tnewline\ncarriage\rbell\x07 del\x7f",
                               std::string("nul\0inside", 10),
                               "\xC3\xA9t\xC3\xA9 \xE4\xBA\xBA \xF0\x9F\x98\x80 \xF4\x8F\xBF\xBF"};
  for (const std::string& name : names) EXPECT_EQ(parse_string(json_string(name)), name);
}

TEST(JsonText, BytesThatAreNotUtf8BecomeTheReplacementCharacter) {
  const std::string kReplacement = "\xEF\xBF\xBD";
  const struct {
    std::string in, out;
  } cases[] = {
      {"latin1 caf\xE9.npz", "latin1 caf" + kReplacement + ".npz"},
      {"\xC3\x28", kReplacement + "("},                              // bad continuation
      {"\xC0\xAF", kReplacement + kReplacement},                     // overlong '/'
      {"\xED\xA0\x80", kReplacement + kReplacement + kReplacement},  // a UTF-16 surrogate
      {"\xF4\x90\x80\x80",
       kReplacement + kReplacement + kReplacement + kReplacement},  // > U+10FFFF
      {"cut \xE2\x82", "cut " + kReplacement + kReplacement},
      {"\xFF\xFE", kReplacement + kReplacement},
  };
  for (const auto& c : cases) EXPECT_EQ(parse_string(json_string(c.in)), c.out);
}

TEST(JsonText, AnyBytesGiveValidJson) {
  std::mt19937 rng(16);
  for (int trial = 0; trial < 3000; ++trial) {
    std::string bytes(rng() % 24, '\0');
    for (char& b : bytes) b = static_cast<char>(rng());
    const std::string literal = json_string(bytes);
    EXPECT_TRUE(nlohmann::json::accept(literal)) << trial;
  }
}

TEST(JsonText, NumbersThatAreNotFiniteAreNull) {
  EXPECT_EQ(json_number(0.25), "0.25");
  EXPECT_EQ(json_number(1.0 / 3.0, 4), "0.3333");
  EXPECT_EQ(json_number(std::numeric_limits<double>::infinity()), "null");
  EXPECT_EQ(json_number(std::nan("")), "null");
  EXPECT_TRUE(nlohmann::json::accept("[" + json_number(-1e300) + "]"));
}

}  // namespace
}  // namespace t2mx::exporter
