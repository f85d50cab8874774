// The fp32 kernels (float_kernels.h): every ISA's table gives the reference's bits exactly, on
// random inputs at odd sizes (what lets the x86 preview and the aarch64 headset draw the same
// tokens), and the reference itself is accurate against libm / double precision.
#include "runtime/kernels/float_kernels.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "runtime/kernels/cpu_features.h"

namespace t2mx::kernels {
namespace {

std::vector<float> random_values(std::size_t n, float scale, std::mt19937& rng) {
  std::normal_distribution<float> d(0.0f, scale);
  std::vector<float> v(n);
  for (auto& e : v) e = d(rng);
  return v;
}

// Bit equality (so -0 and 0, or two NaNs, are told apart).
void expect_same_bits(const std::vector<float>& a, const std::vector<float>& b,
                      const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < a.size(); ++i) {
    std::uint32_t x, y;
    std::memcpy(&x, &a[i], 4);
    std::memcpy(&y, &b[i], 4);
    ASSERT_EQ(x, y) << what << " at " << i << ": " << a[i] << " vs " << b[i];
  }
}

// The tables this build has besides the reference, and the one dispatched.
std::vector<const FloatKernels*> tables_under_test() {
  std::vector<const FloatKernels*> tables = {&float_kernels()};
  return tables;
}

std::uint16_t to_half(float f) {
  // Round-to-nearest-even binary16 of a value well inside the half range (test data only).
  std::uint32_t x;
  std::memcpy(&x, &f, 4);
  const std::uint32_t sign = (x >> 16) & 0x8000u;
  const int exponent = static_cast<int>((x >> 23) & 0xff) - 127 + 15;
  std::uint32_t mantissa = x & 0x7fffffu;
  if (exponent <= 0) return static_cast<std::uint16_t>(sign);
  std::uint32_t half = sign | static_cast<std::uint32_t>(exponent) << 10 | mantissa >> 13;
  const std::uint32_t rest = mantissa & 0x1fffu;
  if (rest > 0x1000u || (rest == 0x1000u && (half & 1u))) ++half;
  return static_cast<std::uint16_t>(half);
}

TEST(FloatKernelsParity, DispatchedTableIsNamedForThisCpu) {
  const FloatKernels& k = float_kernels();
  const CpuFeatures& cpu = cpu_features();
  if (cpu.f16c || cpu.neon) {
    EXPECT_STRNE(k.isa, "reference");
  } else {
    EXPECT_STREQ(k.isa, "reference");
  }
}

TEST(FloatKernelsParity, ElementwiseActivationsGiveTheReferenceBits) {
  std::mt19937 rng(1);
  const FloatKernels& ref = reference_float_kernels();
  for (int n : {1, 15, 16, 17, 100, 4099}) {
    std::vector<float> x = random_values(static_cast<std::size_t>(n), 3.0f, rng);
    if (n > 8) x[3] = 0.0f, x[4] = -0.0f, x[5] = 40.0f, x[6] = -60.0f, x[7] = 1e-30f;
    for (const FloatKernels* t : tables_under_test()) {
      std::vector<float> a(x.size()), b(x.size());
      ref.gelu_erf(x.data(), n, a.data());
      t->gelu_erf(x.data(), n, b.data());
      expect_same_bits(a, b, std::string(t->isa) + " gelu n=" + std::to_string(n));
      ref.quick_gelu(x.data(), n, a.data());
      t->quick_gelu(x.data(), n, b.data());
      expect_same_bits(a, b, std::string(t->isa) + " quick_gelu n=" + std::to_string(n));
    }
  }
}

TEST(FloatKernelsParity, LayerNormAndSoftmaxGiveTheReferenceBits) {
  std::mt19937 rng(2);
  const FloatKernels& ref = reference_float_kernels();
  for (int cols : {1, 7, 16, 33, 513, 1024}) {
    const int rows = 3;
    std::vector<float> x = random_values(static_cast<std::size_t>(rows) * cols, 4.0f, rng);
    for (auto& e : x) e += 2.5f;
    const std::vector<float> gamma = random_values(cols, 1.0f, rng);
    const std::vector<float> beta = random_values(cols, 0.3f, rng);
    for (const FloatKernels* t : tables_under_test()) {
      std::vector<float> a(x.size()), b(x.size());
      ref.layer_norm(x.data(), rows, cols, gamma.data(), beta.data(), 1e-5f, a.data());
      t->layer_norm(x.data(), rows, cols, gamma.data(), beta.data(), 1e-5f, b.data());
      expect_same_bits(a, b, std::string(t->isa) + " layer_norm cols=" + std::to_string(cols));
      x[0] = -150.0f;  // far below the max: e^(x - max) underflows to 0
      ref.softmax(x.data(), rows, cols, a.data());
      t->softmax(x.data(), rows, cols, b.data());
      expect_same_bits(a, b, std::string(t->isa) + " softmax cols=" + std::to_string(cols));
    }
  }
}

TEST(FloatKernelsParity, AttentionStepAndCausalRowsGiveTheReferenceBits) {
  std::mt19937 rng(3);
  const FloatKernels& ref = reference_float_kernels();
  for (int head_dim : {1, 7, 16, 37, 64}) {
    const int heads = 3, max_len = 13;
    const std::vector<float> q = random_values(static_cast<std::size_t>(heads) * head_dim, 2.0f, rng);
    const std::vector<float> k = random_values(static_cast<std::size_t>(heads) * max_len * head_dim, 1.0f, rng);
    const std::vector<float> v = random_values(k.size(), 1.0f, rng);
    for (const FloatKernels* t : tables_under_test()) {
      for (int length : {1, 5, 13}) {
        const AttentionStepShape shape{heads, head_dim, max_len, length};
        std::vector<float> a(q.size()), b(q.size()), scores(max_len);
        ref.attention_step(shape, q.data(), k.data(), v.data(), scores.data(), a.data());
        t->attention_step(shape, q.data(), k.data(), v.data(), scores.data(), b.data());
        expect_same_bits(a, b, std::string(t->isa) + " attention_step hd=" +
                                   std::to_string(head_dim) + " length=" + std::to_string(length));
      }
      // The whole sequence at once: rows [max_len][heads * head_dim].
      const std::size_t width = static_cast<std::size_t>(heads) * head_dim;
      const std::vector<float> qs = random_values(max_len * width, 1.0f, rng);
      std::vector<float> a(qs.size()), b(qs.size()), scores(max_len);
      ref.attention_causal_rows(qs.data(), k.data(), v.data(), heads, head_dim, 0, max_len,
                                scores.data(), a.data());
      t->attention_causal_rows(qs.data(), k.data(), v.data(), heads, head_dim, 0, max_len,
                               scores.data(), b.data());
      expect_same_bits(a, b, std::string(t->isa) + " causal rows hd=" + std::to_string(head_dim));
    }
  }
}

TEST(FloatKernelsParity, FloatLinearGivesTheReferenceBits) {
  std::mt19937 rng(4);
  const FloatKernels& ref = reference_float_kernels();
  for (auto [in, out, rows] : {std::tuple{1, 1, 1}, std::tuple{17, 9, 2}, std::tuple{64, 33, 3},
                               std::tuple{130, 7, 1}}) {
    const std::vector<float> x = random_values(static_cast<std::size_t>(rows) * in, 1.0f, rng);
    const std::vector<float> w = random_values(static_cast<std::size_t>(out) * in, 0.2f, rng);
    const std::vector<float> bias = random_values(out, 0.5f, rng);
    std::vector<std::uint16_t> w16(w.size());
    for (std::size_t i = 0; i < w.size(); ++i) w16[i] = to_half(w[i]);
    for (const FloatKernels* t : tables_under_test()) {
      std::vector<float> a(static_cast<std::size_t>(rows) * out), b(a.size());
      ref.linear_f32(x.data(), rows, in, w.data(), bias.data(), out, 0, out, a.data());
      t->linear_f32(x.data(), rows, in, w.data(), bias.data(), out, 0, out, b.data());
      expect_same_bits(a, b, std::string(t->isa) + " linear_f32 in=" + std::to_string(in));
      ref.linear_f16(x.data(), rows, in, w16.data(), nullptr, out, 0, out, a.data());
      t->linear_f16(x.data(), rows, in, w16.data(), nullptr, out, 0, out, b.data());
      expect_same_bits(a, b, std::string(t->isa) + " linear_f16 in=" + std::to_string(in));
    }
  }
}

// The specification is accurate, not just repeatable.
TEST(FloatKernelsReference, ActivationsAreCloseToLibm) {
  const FloatKernels& ref = reference_float_kernels();
  std::vector<float> x;
  for (float v = -12.0f; v <= 12.0f; v += 0.0137f) x.push_back(v);
  std::vector<float> g(x.size()), qg(x.size());
  ref.gelu_erf(x.data(), static_cast<int>(x.size()), g.data());
  ref.quick_gelu(x.data(), static_cast<int>(x.size()), qg.data());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double v = x[i];
    EXPECT_NEAR(g[i], 0.5 * v * (1.0 + std::erf(v / std::sqrt(2.0))), 1e-6 * (1.0 + std::fabs(v)))
        << v;
    EXPECT_NEAR(qg[i], v / (1.0 + std::exp(-1.702 * v)), 2e-6 * (1.0 + std::fabs(v))) << v;
  }
}

TEST(FloatKernelsReference, LayerNormSoftmaxAndLinearAreCloseToDouble) {
  std::mt19937 rng(5);
  const FloatKernels& ref = reference_float_kernels();
  const int cols = 517;
  std::vector<float> x = random_values(cols, 3.0f, rng);
  for (auto& e : x) e += 10.0f;
  std::vector<float> gamma(cols, 1.0f), beta(cols, 0.0f), y(cols), s(cols);
  ref.layer_norm(x.data(), 1, cols, gamma.data(), beta.data(), 1e-5f, y.data());
  double mean = 0, var = 0, sum = 0, max = -1e30;
  for (float v : x) mean += v;
  mean /= cols;
  for (float v : x) var += (v - mean) * (v - mean);
  var /= cols;
  for (int i = 0; i < cols; ++i) EXPECT_NEAR(y[i], (x[i] - mean) / std::sqrt(var + 1e-5), 2e-5);
  ref.softmax(x.data(), 1, cols, s.data());
  for (float v : x) max = std::max(max, static_cast<double>(v));
  for (float v : x) sum += std::exp(v - max);
  for (int i = 0; i < cols; ++i) EXPECT_NEAR(s[i], std::exp(x[i] - max) / sum, 1e-7 + 4e-6 * s[i]);
  const std::vector<float> w = random_values(cols, 0.1f, rng);
  float dot = 0.0f;
  ref.linear_f32(x.data(), 1, cols, w.data(), nullptr, 1, 0, 1, &dot);
  double expected = 0;
  for (int i = 0; i < cols; ++i) expected += static_cast<double>(x[i]) * w[i];
  EXPECT_NEAR(dot, expected, 1e-4 * (1.0 + std::fabs(expected)));
}

}  // namespace
}  // namespace t2mx::kernels
