// exact_math.h against libm (double): a few ulp on the ranges the GPT uses, and the position
// table against T2M-GPT's formula.
#include "runtime/gpt/exact_math.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "runtime/gpt/gpt_model.h"

namespace t2mx::gpt {
namespace {

TEST(ExactMath, ExpIsWithinAFewUlpOfLibm) {
  for (double x = -700.0; x <= 700.0; x += 0.731) {
    const double want = std::exp(x);
    EXPECT_NEAR(exact_exp(x), want, 4e-16 * want) << x;
  }
  EXPECT_EQ(exact_exp(0.0), 1.0);
  EXPECT_EQ(exact_exp(-800.0), 0.0);
}

TEST(ExactMath, SinCosAreWithinAFewUlpOfLibm) {
  for (double x = -5000.0; x <= 5000.0; x += 0.377) {
    double s, c;
    exact_sin_cos(x, &s, &c);
    EXPECT_NEAR(s, std::sin(x), 1e-15) << x;
    EXPECT_NEAR(c, std::cos(x), 1e-15) << x;
  }
}

TEST(SinusoidalPositions, AreT2mGptsTable) {
  const int positions = 129, e = 512;
  std::vector<float> table(static_cast<std::size_t>(positions) * e);
  sinusoidal_positions(positions, e, table.data());
  for (int p = 0; p < positions; p += 7) {
    for (int i = 0; i < e; i += 2) {
      const double w = std::exp(-i * std::log(10000.0) / e);
      EXPECT_NEAR(table[p * e + i], std::sin(p * w), 1e-7) << p << " " << i;
      EXPECT_NEAR(table[p * e + i + 1], std::cos(p * w), 1e-7) << p << " " << i;
    }
  }
}

}  // namespace
}  // namespace t2mx::gpt
