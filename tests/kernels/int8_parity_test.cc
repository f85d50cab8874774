// Every fast int8 backend against the reference kernels, on random inputs at odd sizes,
// with and without threads. t2mx's own kernels must match exactly (integer sums are exact
// and the epilogue does the same float operations); XNNPACK may round differently by 1 LSB.
// A backend this CPU or build lacks is skipped and says so.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <random>
#include <vector>

#include "platform/thread_pool.h"
#include "runtime/kernels/conv1d_int8.h"
#include "runtime/kernels/dispatch.h"
#include "runtime/kernels/kernels.h"
#include "runtime/kernels/linear_int8.h"
#include "runtime/kernels/reference/linear_int8.h"
#include "runtime/kernels/reference/quantize_rows.h"

namespace t2mx::kernels {
namespace {

struct RandomLayer {
  std::vector<std::int8_t> weights;
  std::vector<float> weight_scales;
  std::vector<std::int32_t> bias_q;
  std::vector<float> bias;
};

RandomLayer make_layer(int out, std::size_t per_out, std::mt19937& rng) {
  RandomLayer layer;
  std::uniform_int_distribution<int> w(-127, 127);
  std::uniform_real_distribution<float> scale(0.001f, 0.05f);
  std::uniform_int_distribution<int> b(-3000, 3000);
  std::uniform_real_distribution<float> bf(-1.0f, 1.0f);
  layer.weights.resize(static_cast<std::size_t>(out) * per_out);
  for (auto& v : layer.weights) v = static_cast<std::int8_t>(w(rng));
  for (int o = 0; o < out; ++o) {
    layer.weight_scales.push_back(scale(rng));
    layer.bias_q.push_back(b(rng));
    layer.bias.push_back(bf(rng));
  }
  return layer;
}

// Activations with the slack the int8 layers may read past the end (filled with junk, which
// must not change any result).
std::vector<std::int8_t> make_input(std::size_t count, int lo, std::mt19937& rng) {
  std::uniform_int_distribution<int> x(lo, 127);
  std::vector<std::int8_t> v(count + kInt8InputPaddingBytes);
  for (auto& e : v) e = static_cast<std::int8_t>(x(rng));
  return v;
}

class Int8BackendParity : public ::testing::TestWithParam<Int8Backend> {
 protected:
  void SetUp() override {
    if (!int8_backend_available(GetParam())) {
      GTEST_SKIP() << int8_backend_name(GetParam()) << " is not available on this CPU/build";
    }
  }
  bool is_xnnpack() const { return GetParam() == Int8Backend::kXnnpack; }
};

struct LinearSize {
  int in, out, rows;
};
const LinearSize kLinearSizes[] = {{37, 29, 1},  {37, 29, 3}, {37, 29, 7}, {64, 48, 5},
                                   {129, 17, 2}, {1, 1, 1},   {200, 70, 9}};

// A dynamic per-row linear spec over `layer` (which must outlive it): in -> out, no bias.
LinearInt8Spec make_random_linear_spec(int in, int out, const RandomLayer& layer) {
  LinearInt8Spec spec;
  spec.in_features = in;
  spec.out_features = out;
  spec.weights = layer.weights.data();
  spec.weight_scales = layer.weight_scales.data();
  return spec;
}

// The same with a static per-tensor input (scale 0.02, `input_zero_point`) and layer.bias_q.
LinearInt8Spec make_random_static_linear_spec(const LinearSize& size, const RandomLayer& layer,
                                              std::int32_t input_zero_point) {
  LinearInt8Spec spec = make_random_linear_spec(size.in, size.out, layer);
  spec.input = InputQuantization::kStaticPerTensor;
  spec.input_scale = 0.02f;
  spec.input_zero_point = input_zero_point;
  spec.bias_q = layer.bias_q.data();
  return spec;
}

TEST_P(Int8BackendParity, DynamicPerRowLinearMatchesReferenceExactly) {
  std::mt19937 rng(1);
  platform::ThreadPool two(2), three(3);
  for (const LinearSize& size : kLinearSizes) {
    RandomLayer layer = make_layer(size.out, size.in, rng);
    LinearInt8Spec spec = make_random_linear_spec(size.in, size.out, layer);
    spec.bias = size.rows % 2 ? layer.bias.data() : nullptr;
    auto op = LinearInt8::create(spec, GetParam());
    if (is_xnnpack()) {
      EXPECT_FALSE(op.ok()) << "XNNPACK has no dynamic per-row linear";
      return;
    }
    ASSERT_TRUE(op.ok()) << op.status().message();
    std::vector<std::int8_t> x =
        make_input(static_cast<std::size_t>(size.rows) * size.in, -127, rng);
    std::vector<float> row_scales(size.rows);
    for (int r = 0; r < size.rows; ++r) row_scales[r] = 0.01f * (r + 1);
    std::vector<float> expected(static_cast<std::size_t>(size.rows) * size.out);
    reference::linear_int8_f32(spec, x.data(), row_scales.data(), size.rows, expected.data());
    for (platform::ThreadPool* pool : {static_cast<platform::ThreadPool*>(nullptr), &two, &three}) {
      std::vector<float> y(expected.size(), -1.0f);
      ASSERT_TRUE(op->run(x.data(), row_scales.data(), size.rows, y.data(), pool).is_ok());
      for (std::size_t i = 0; i < y.size(); ++i) {
        ASSERT_EQ(y[i], expected[i])
            << "in=" << size.in << " out=" << size.out << " rows=" << size.rows << " at " << i;
      }
    }
  }
}

TEST_P(Int8BackendParity, StaticLinearWithFloatOutputMatchesReference) {
  if (is_xnnpack()) GTEST_SKIP() << "XNNPACK qc8 has int8 output only";
  std::mt19937 rng(2);
  platform::ThreadPool two(2);
  for (const LinearSize& size : kLinearSizes) {
    RandomLayer layer = make_layer(size.out, size.in, rng);
    LinearInt8Spec spec = make_random_static_linear_spec(size, layer, -7);
    auto op = LinearInt8::create(spec, GetParam());
    ASSERT_TRUE(op.ok()) << op.status().message();
    std::vector<std::int8_t> x =
        make_input(static_cast<std::size_t>(size.rows) * size.in, -128, rng);
    std::vector<float> expected(static_cast<std::size_t>(size.rows) * size.out), y(expected.size());
    reference::linear_int8_f32(spec, x.data(), nullptr, size.rows, expected.data());
    ASSERT_TRUE(op->run(x.data(), nullptr, size.rows, y.data(), &two).is_ok());
    for (std::size_t i = 0; i < y.size(); ++i) ASSERT_EQ(y[i], expected[i]) << "at " << i;
  }
}

TEST_P(Int8BackendParity, StaticLinearWithInt8OutputMatchesReference) {
  std::mt19937 rng(3);
  platform::ThreadPool two(2);
  const int tolerance = is_xnnpack() ? 1 : 0;
  for (const LinearSize& size : kLinearSizes) {
    RandomLayer layer = make_layer(size.out, size.in, rng);
    LinearInt8Spec spec = make_random_static_linear_spec(size, layer, 5);
    spec.output = OutputType::kInt8;
    // A scale that spreads outputs over the int8 range and saturates a few.
    spec.output_scale =
        0.02f * 0.025f * 127.0f * 40.0f * std::sqrt(static_cast<float>(size.in)) / 100.0f;
    spec.output_zero_point = 11;
    auto op = LinearInt8::create(spec, GetParam());
    ASSERT_TRUE(op.ok()) << op.status().message();
    std::vector<std::int8_t> x =
        make_input(static_cast<std::size_t>(size.rows) * size.in, -128, rng);
    std::vector<std::int8_t> expected(static_cast<std::size_t>(size.rows) * size.out),
        y(expected.size());
    reference::linear_int8_i8(spec, x.data(), size.rows, expected.data());
    for (platform::ThreadPool* pool : {static_cast<platform::ThreadPool*>(nullptr), &two}) {
      ASSERT_TRUE(op->run(x.data(), size.rows, y.data(), pool).is_ok());
      for (std::size_t i = 0; i < y.size(); ++i) {
        ASSERT_LE(std::abs(y[i] - expected[i]), tolerance)
            << "in=" << size.in << " out=" << size.out << " rows=" << size.rows << " at " << i;
      }
    }
  }
}

struct ConvCase {
  int in, out, kernel, stride, dilation, padding, time;
};
const ConvCase kConvCases[] = {
    {13, 19, 3, 2, 9, 9, 40},  // dilated residual conv, strided
    {11, 21, 4, 2, 1, 1, 17},  // the encoder's downsampling conv (k=4, s=2, p=1)
    {7, 33, 3, 1, 3, 3, 10},   // Resnet1D dilation 3
    {5, 3, 3, 1, 1, 1, 1},     // one time step: both neighbours are padding
    {9, 17, 1, 1, 1, 0, 6},    // pointwise
};

TEST_P(Int8BackendParity, Conv1dMatchesReference) {
  std::mt19937 rng(4);
  platform::ThreadPool two(2);
  const int tolerance = is_xnnpack() ? 1 : 0;
  for (const ConvCase& c : kConvCases) {
    RandomLayer layer = make_layer(c.out, static_cast<std::size_t>(c.kernel) * c.in, rng);
    Conv1dInt8Spec spec;
    spec.in_channels = c.in;
    spec.out_channels = c.out;
    spec.kernel_size = c.kernel;
    spec.stride = c.stride;
    spec.dilation = c.dilation;
    spec.padding = c.padding;
    spec.weights = layer.weights.data();
    spec.weight_scales = layer.weight_scales.data();
    spec.input_scale = 0.03f;
    spec.input_zero_point = -9;
    spec.bias_q = layer.bias_q.data();
    spec.output = OutputType::kInt8;
    spec.output_scale =
        0.03f * 0.025f * 127.0f * 40.0f * std::sqrt(float(c.in * c.kernel)) / 100.0f;
    spec.output_zero_point = -4;
    std::vector<std::int8_t> x = make_input(static_cast<std::size_t>(c.time) * c.in, -128, rng);
    auto op = Conv1dInt8::create(spec, GetParam());
    ASSERT_TRUE(op.ok()) << op.status().message();
    const int out_time = op->output_length(c.time);
    ASSERT_GT(out_time, 0);
    std::vector<std::int8_t> expected(static_cast<std::size_t>(out_time) * c.out),
        y(expected.size());
    reference::conv1d_int8_i8(spec, x.data(), c.time, expected.data());
    for (platform::ThreadPool* pool : {static_cast<platform::ThreadPool*>(nullptr), &two}) {
      ASSERT_TRUE(op->run(x.data(), c.time, y.data(), pool).is_ok());
      for (std::size_t i = 0; i < y.size(); ++i) {
        ASSERT_LE(std::abs(y[i] - expected[i]), tolerance)
            << "conv k=" << c.kernel << " d=" << c.dilation << " s=" << c.stride << " at " << i;
      }
    }
    if (is_xnnpack()) continue;  // fp32 output: own kernels only
    spec.output = OutputType::kFloat32;
    auto op_f = Conv1dInt8::create(spec, GetParam());
    ASSERT_TRUE(op_f.ok()) << op_f.status().message();
    std::vector<float> expected_f(expected.size()), y_f(expected.size());
    reference::conv1d_int8_f32(spec, x.data(), c.time, expected_f.data());
    ASSERT_TRUE(op_f->run(x.data(), c.time, y_f.data(), &two).is_ok());
    for (std::size_t i = 0; i < y_f.size(); ++i) ASSERT_EQ(y_f[i], expected_f[i]) << "at " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(Backends, Int8BackendParity,
                         ::testing::Values(Int8Backend::kAvx2, Int8Backend::kAvx512Vnni,
                                           Int8Backend::kNeonDotprod, Int8Backend::kNeon,
                                           Int8Backend::kXnnpack),
                         [](const ::testing::TestParamInfo<Int8Backend>& info) {
                           return std::string(int8_backend_name(info.param));
                         });

TEST(QuantizeRowsParity, DispatchedKernelMatchesReferenceExactly) {
  std::mt19937 rng(5);
  std::normal_distribution<float> value(0.0f, 3.0f);
  for (int cols : {1, 3, 8, 37, 101, 512}) {
    const int rows = 3;
    std::vector<float> x(static_cast<std::size_t>(rows) * cols);
    for (auto& v : x) v = value(rng);
    // Exact halves after scaling, to exercise the rounding rule: x = absmax * (k + 0.5) / 127.
    x[0] = 127.0f;
    if (cols > 2) x[1] = 2.5f;
    std::vector<std::int8_t> q(x.size()), q_ref(x.size());
    std::vector<float> s(rows), s_ref(rows);
    ASSERT_TRUE(quantize_rows(x.data(), rows, cols, q.data(), s.data()).is_ok());
    reference::quantize_rows(x.data(), rows, cols, q_ref.data(), s_ref.data());
    for (int r = 0; r < rows; ++r) ASSERT_EQ(s[r], s_ref[r]) << "cols " << cols;
    for (std::size_t i = 0; i < q.size(); ++i)
      ASSERT_EQ(q[i], q_ref[i]) << "cols " << cols << " at " << i;
  }
}

TEST(DynamicLinearEndToEnd, QuantizedProductApproximatesTheFloatProduct) {
  // fp32 x -> quantize_rows -> LinearInt8 (auto backend) against a float matrix product:
  // checks that the pieces fit together the way the GPT uses them.
  std::mt19937 rng(6);
  const int in = 96, out = 40, rows = 3;
  RandomLayer layer = make_layer(out, in, rng);
  std::normal_distribution<float> value(0.0f, 1.0f);
  std::vector<float> x(static_cast<std::size_t>(rows) * in);
  for (auto& v : x) v = value(rng);
  std::vector<std::int8_t> xq(x.size() + kInt8InputPaddingBytes);
  std::vector<float> scales(rows), y(static_cast<std::size_t>(rows) * out);
  ASSERT_TRUE(quantize_rows(x.data(), rows, in, xq.data(), scales.data()).is_ok());
  const LinearInt8Spec spec = make_random_linear_spec(in, out, layer);
  auto op = LinearInt8::create(spec);
  ASSERT_TRUE(op.ok()) << op.status().message();
  ASSERT_TRUE(op->run(xq.data(), scales.data(), rows, y.data(), nullptr).is_ok());
  for (int r = 0; r < rows; ++r) {
    for (int o = 0; o < out; ++o) {
      double exact = 0.0, magnitude = 0.0;
      for (int i = 0; i < in; ++i) {
        const double w = layer.weights[o * in + i] * static_cast<double>(layer.weight_scales[o]);
        exact += w * x[r * in + i];
        magnitude += std::fabs(w * x[r * in + i]);
      }
      EXPECT_NEAR(y[r * out + o], exact, 0.01 * magnitude + 1e-6);
    }
  }
}

}  // namespace
}  // namespace t2mx::kernels
