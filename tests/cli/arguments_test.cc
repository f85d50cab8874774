// t2mx-train's argument reader: the numbers it accepts are the numbers given. Found by
// adversarial testing: `--seed 99999999999999999999` silently became 2^64 - 1, and
// `--temperature nan` was accepted.
#include "training/cli/arguments.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace t2mx::train_cli {
namespace {

TEST(Arguments, UnsignedIntegersPastTwoToTheSixtyFourAreRefusedNotClamped) {
  unsigned long long v = 7;
  EXPECT_TRUE(parse_uint64("18446744073709551615", &v));
  EXPECT_EQ(v, 18446744073709551615ull);
  for (const char* bad : {"18446744073709551616", "99999999999999999999", "-1", " 5", "+5", "5x",
                          "0x10", "", "1e3"}) {
    v = 7;
    EXPECT_FALSE(parse_uint64(bad, &v)) << bad;
    EXPECT_EQ(v, 7u) << bad;
  }
  EXPECT_TRUE(parse_uint64("0", &v));
  EXPECT_EQ(v, 0u);
}

TEST(Arguments, FloatsMustBeFiniteNumbers) {
  float f = 3.0f;
  for (const char* bad : {"nan", "NaN", "-nan", "inf", "-Infinity", "1e39", "-1e40", "", "1.5x"}) {
    f = 3.0f;
    EXPECT_FALSE(parse_float(bad, &f)) << bad;
    EXPECT_EQ(f, 3.0f) << bad;
  }
  EXPECT_TRUE(parse_float("0.5", &f));
  EXPECT_EQ(f, 0.5f);
  EXPECT_TRUE(parse_float("1e-30", &f));  // tiny but a number; the callers check their ranges
  EXPECT_EQ(f, 1e-30f);
}

TEST(Arguments, ACommaListKeepsEveryItemEmptyOnesIncluded) {
  EXPECT_EQ(split_comma_list("real,vq"), (std::vector<std::string>{"real", "vq"}));
  EXPECT_EQ(split_comma_list("a,,b,"), (std::vector<std::string>{"a", "", "b", ""}));
  EXPECT_EQ(split_comma_list(""), (std::vector<std::string>{""}));
}

TEST(Arguments, OptionsValuesAndPositionalsInAnyOrder) {
  std::vector<std::string> words = {"import", "--seed=3", "src", "-o", "out", "--quiet"};
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  Arguments args;
  std::string error;
  ASSERT_TRUE(parse_arguments(
      static_cast<int>(argv.size()), argv.data(),
      {{"--seed", nullptr, true}, {"--output", "-o", true}, {"--quiet", nullptr, false}}, &args,
      &error))
      << error;
  EXPECT_EQ(args.get("--seed"), "3");
  EXPECT_EQ(args.get("--output"), "out");
  EXPECT_TRUE(args.has("--quiet"));
  EXPECT_EQ(args.positional, std::vector<std::string>{"src"});
  std::vector<std::string> unknown_words = {"import", "--sed", "3"};
  std::vector<char*> unknown;
  for (std::string& w : unknown_words) unknown.push_back(w.data());
  Arguments none;
  EXPECT_FALSE(parse_arguments(3, unknown.data(), {{"--seed", nullptr, true}}, &none, &error));
  EXPECT_EQ(error, "unknown option '--sed'");
}

}  // namespace
}  // namespace t2mx::train_cli
