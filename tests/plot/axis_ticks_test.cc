// Axis ticks: linear ticks are nice steps with the decimals they need, log ticks label decades
// (and 2/5 multiples when the range is short), ranges pad out to readable limits.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tools/plot/axis_ticks.h"

namespace t2mx::plot {
namespace {

std::vector<std::string> labels_of(const std::vector<Tick>& ticks) {
  std::vector<std::string> labels;
  for (const Tick& t : ticks) {
    if (!t.label.empty()) labels.push_back(t.label);
  }
  return labels;
}

TEST(AxisTicks, LinearTicksAreNiceStepsCoveringTheRange) {
  EXPECT_EQ(labels_of(linear_ticks(0.0, 3500.0, 7)),
            (std::vector<std::string>{"0", "500", "1000", "1500", "2000", "2500", "3000", "3500"}));
  EXPECT_EQ(labels_of(linear_ticks(0.0, 1.0, 4)), (std::vector<std::string>{"0.0", "0.5", "1.0"}));
  EXPECT_EQ(labels_of(linear_ticks(-0.3, 0.3, 6)),
            (std::vector<std::string>{"-0.3", "-0.2", "-0.1", "0.0", "0.1", "0.2", "0.3"}));
  EXPECT_EQ(labels_of(linear_ticks(0.013, 0.047, 4)),
            (std::vector<std::string>{"0.02", "0.03", "0.04"}));
  EXPECT_DOUBLE_EQ(nice_step(0.0, 97.0, 5), 20.0);
  EXPECT_TRUE(linear_ticks(1.0, 1.0, 5).empty());
}

TEST(AxisTicks, LogTicksLabelDecadesAndMarkTheMultiples) {
  const std::vector<Tick> ticks = log_ticks(1e-3, 10.0);
  EXPECT_EQ(labels_of(ticks), (std::vector<std::string>{"0.001", "0.01", "0.1", "1", "10"}));
  int minors = 0;
  for (const Tick& t : ticks) minors += !t.major;
  EXPECT_EQ(minors, 4 * 8);  // 2..9 in each of the four decades
  EXPECT_EQ(labels_of(log_ticks(1e-5, 1e6)).front(), "1e-5");
  EXPECT_EQ(labels_of(log_ticks(1e-5, 1e6)).back(), "1e6");
}

TEST(AxisTicks, ShortLogRangeAlsoLabelsTwoAndFiveMultiples) {
  EXPECT_EQ(labels_of(log_ticks(0.02, 7.0)),
            (std::vector<std::string>{"0.02", "0.05", "0.1", "0.2", "0.5", "1", "2", "5"}));
  // Inside one decade: 2, 3 and 5 multiples, so a value can still be read off.
  EXPECT_EQ(labels_of(log_ticks(1.5, 8.0)), (std::vector<std::string>{"2", "3", "5"}));
}

TEST(AxisTicks, RangesPadOutToReadableLimits) {
  AxisRange r = padded_linear_range(3.0, 97.0, 5);
  EXPECT_DOUBLE_EQ(r.lo, 0.0);
  EXPECT_DOUBLE_EQ(r.hi, 100.0);
  r = padded_linear_range(2.0, 2.0, 5);
  EXPECT_LT(r.lo, 2.0);
  EXPECT_GT(r.hi, 2.0);
  r = padded_log_range(0.03, 7.0);
  EXPECT_DOUBLE_EQ(r.lo, 0.02);
  EXPECT_DOUBLE_EQ(r.hi, 10.0);
  r = padded_log_range(1.0, 100.0);
  EXPECT_DOUBLE_EQ(r.lo, 1.0);
  EXPECT_DOUBLE_EQ(r.hi, 100.0);
}

TEST(AxisTicks, LabelsNeverReadMinusZero) {
  EXPECT_EQ(format_tick(-1e-17, 0.1), "0.0");
  EXPECT_EQ(format_tick(0.0, 500.0), "0");
  EXPECT_EQ(format_tick(2.5e-5, 1e-5), "2.5e-05");
}

}  // namespace
}  // namespace t2mx::plot
