// Deterministic double exp / sin / cos (see exact_math.h): range reduction, then Taylor
// polynomials long enough for double precision on the reduced range, evaluated by Horner.
#include "runtime/gpt/exact_math.h"

#include <cstdint>
#include <cstring>

namespace t2mx::gpt {
namespace {

// 2^n for n in [-1022, 1023], from the exponent bits.
double power_of_two(int n) {
  const std::uint64_t bits = static_cast<std::uint64_t>(n + 1023) << 52;
  double d;
  std::memcpy(&d, &bits, sizeof d);
  return d;
}

// Nearest integer of x (|x| < 2^31), ties away from zero: plain operations only.
int nearest(double x) {
  return static_cast<int>(x >= 0.0 ? x + 0.5 : x - 0.5);
}

}  // namespace

double exact_exp(double x) {
  if (x < -700.0) return 0.0;
  if (x > 700.0) x = 700.0;
  // x = n ln2 + r, |r| <= ln2 / 2; ln2 in two parts so n * ln2_hi is exact.
  constexpr double kLn2Hi = 6.93147180369123816490e-01, kLn2Lo = 1.90821492927058770002e-10;
  constexpr double kInvLn2 = 1.44269504088896338700e+00;
  const int n = nearest(x * kInvLn2);
  const double r = (x - n * kLn2Hi) - n * kLn2Lo;
  // e^r = sum r^k / k!, k <= 17: the 18th term is < 1e-20 on |r| <= 0.347.
  double p = 1.0;
  for (int k = 17; k >= 1; --k) p = 1.0 + p * r / k;
  // 2^n may not be a normal double at the ends of the range: split it.
  const int half = n / 2;
  return p * power_of_two(half) * power_of_two(n - half);
}

void exact_sin_cos(double x, double* sin_x, double* cos_x) {
  // x = k pi/2 + r, |r| <= pi/4, pi/2 in three parts (each product k * part exact for |k| <
  // 2^20).
  constexpr double kPio2_1 = 1.57079632673412561417e+00;
  constexpr double kPio2_2 = 6.07710050650619224932e-11;
  constexpr double kPio2_3 = 2.02226624879595063154e-21;
  constexpr double kTwoOverPi = 6.36619772367581382433e-01;
  const int k = nearest(x * kTwoOverPi);
  const double r = ((x - k * kPio2_1) - k * kPio2_2) - k * kPio2_3;
  const double r2 = r * r;
  // sin r = r sum (-r^2)^j / (2j+1)!, cos r = sum (-r^2)^j / (2j)!, j <= 11.
  double s = 1.0, c = 1.0;
  for (int j = 11; j >= 1; --j) {
    s = 1.0 - s * r2 / ((2.0 * j) * (2.0 * j + 1.0));
    c = 1.0 - c * r2 / ((2.0 * j - 1.0) * (2.0 * j));
  }
  s *= r;
  switch (((k % 4) + 4) % 4) {
    case 0:
      *sin_x = s, *cos_x = c;
      break;
    case 1:
      *sin_x = c, *cos_x = -s;
      break;
    case 2:
      *sin_x = -s, *cos_x = -c;
      break;
    default:
      *sin_x = -c, *cos_x = s;
      break;
  }
}

}  // namespace t2mx::gpt
