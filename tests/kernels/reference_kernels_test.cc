// The reference kernels (the specification) against values computed by hand on tiny cases.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "runtime/kernels/kernels.h"
#include "runtime/kernels/reference/linear_int8.h"

namespace t2mx::kernels {
namespace {

TEST(ReferenceLinearInt8, DynamicPerRowMatchesHandComputedSums) {
  // w = [[1, 2, 3], [-1, 0, 4]], x rows [1, 1, 1] and [2, -3, 5].
  const std::int8_t w[] = {1, 2, 3, -1, 0, 4};
  const float w_scale[] = {0.5f, 0.25f};
  const float bias[] = {1.0f, -1.0f};
  const std::int8_t x[] = {1, 1, 1, 2, -3, 5};
  const float row_scales[] = {2.0f, 0.5f};
  LinearInt8Spec spec;
  spec.in_features = 3;
  spec.out_features = 2;
  spec.weights = w;
  spec.weight_scales = w_scale;
  spec.bias = bias;
  ASSERT_TRUE(validate_linear_spec(spec).is_ok());
  float y[4];
  reference::linear_int8_f32(spec, x, row_scales, 2, y);
  // Row 0: sums 6 and 3 -> 6*0.5*2+1 = 7, 3*0.25*2-1 = 0.5.
  // Row 1: sums 2-6+15 = 11 and -2+20 = 18 -> 11*0.5*0.5+1 = 3.75, 18*0.25*0.5-1 = 1.25.
  EXPECT_FLOAT_EQ(y[0], 7.0f);
  EXPECT_FLOAT_EQ(y[1], 0.5f);
  EXPECT_FLOAT_EQ(y[2], 3.75f);
  EXPECT_FLOAT_EQ(y[3], 1.25f);
}

TEST(ReferenceLinearInt8, StaticInt8OutputSubtractsZeroPointRoundsHalfToEvenAndSaturates) {
  const std::int8_t w[] = {1, 1, 2, 2, 127, 127};
  const float w_scale[] = {1.0f, 1.0f, 1.0f};
  const std::int32_t bias_q[] = {1, 0, 0};
  LinearInt8Spec spec;
  spec.in_features = 2;
  spec.out_features = 3;
  spec.weights = w;
  spec.weight_scales = w_scale;
  spec.input = InputQuantization::kStaticPerTensor;
  spec.input_scale = 0.5f;
  spec.input_zero_point = 3;
  spec.bias_q = bias_q;
  spec.output = OutputType::kInt8;
  spec.output_scale = 1.0f;
  spec.output_zero_point = -2;
  ASSERT_TRUE(validate_linear_spec(spec).is_ok());
  const std::int8_t x[] = {4, 5};  // minus zero point: 1, 2
  std::int8_t y[3];
  reference::linear_int8_i8(spec, x, 1, y);
  // acc0 = 1+2+1 = 4 -> 4*0.5 = 2 -> 2-2 = 0. acc1 = 2+4 = 6 -> 3 -> 1.
  // acc2 = 127*3 = 381 -> 190.5 -> clamps at 127+2 = 129 -> 127.
  EXPECT_EQ(y[0], 0);
  EXPECT_EQ(y[1], 1);
  EXPECT_EQ(y[2], 127);
  // Half to even: acc0 = 5 -> 2.5 -> 2; acc0 = 7 -> 3.5 -> 4.
  const std::int8_t x_25[] = {3 + 2, 3 + 2};  // acc0 = 4 + 1 = 5 -> 2.5 -> 2 -> 0
  reference::linear_int8_i8(spec, x_25, 1, y);
  EXPECT_EQ(y[0], 0);
  const std::int8_t x_35[] = {3 + 3, 3 + 3};  // acc0 = 6 + 1 = 7 -> 3.5 -> 4 -> 2
  reference::linear_int8_i8(spec, x_35, 1, y);
  EXPECT_EQ(y[0], 2);
}

TEST(ReferenceConv1dInt8, StrideDilationAndPaddingPickTheRightRows) {
  // 1 input channel, 1 output channel, kernel [1, 10, 100], stride 2, dilation 2, padding 2.
  const std::int8_t w[] = {1, 10, 100};
  const float w_scale[] = {1.0f};
  Conv1dInt8Spec spec;
  spec.in_channels = 1;
  spec.out_channels = 1;
  spec.kernel_size = 3;
  spec.stride = 2;
  spec.dilation = 2;
  spec.padding = 2;
  spec.weights = w;
  spec.weight_scales = w_scale;
  spec.input_scale = 1.0f;
  spec.input_zero_point = 1;
  spec.output = OutputType::kFloat32;
  ASSERT_TRUE(validate_conv1d_spec(spec).is_ok());
  const std::int8_t x[] = {2, 3, 4, 5, 6};  // minus zero point: 1 2 3 4 5
  // out_len = (5 + 4 - 4 - 1) / 2 + 1 = 3. Output t reads rows 2t-2, 2t, 2t+2.
  ASSERT_EQ(conv1d_output_length(spec, 5), 3);
  float y[3];
  reference::conv1d_int8_f32(spec, x, 5, y);
  EXPECT_FLOAT_EQ(y[0], 0 * 1 + 1 * 10 + 3 * 100);  // rows -2 (pad), 0, 2
  EXPECT_FLOAT_EQ(y[1], 1 * 1 + 3 * 10 + 5 * 100);  // rows 0, 2, 4
  EXPECT_FLOAT_EQ(y[2], 3 * 1 + 5 * 10 + 0 * 100);  // rows 2, 4, 6 (pad)
}

TEST(ReferenceConv1dInt8, WeightLayoutIsOutKernelIn) {
  // 2 inputs, 1 output, kernel 2: w[0][j][i] = {tap0: (1, 2), tap1: (3, 4)}.
  const std::int8_t w[] = {1, 2, 3, 4};
  const float w_scale[] = {1.0f};
  Conv1dInt8Spec spec;
  spec.in_channels = 2;
  spec.out_channels = 1;
  spec.kernel_size = 2;
  spec.weights = w;
  spec.weight_scales = w_scale;
  spec.input_scale = 1.0f;
  const std::int8_t x[] = {1, 10, 100, 50};  // time 0: (1, 10), time 1: (100, 50)
  EXPECT_EQ(reference::conv1d_accumulator(spec, x, 2, 0, 0), 1 * 1 + 2 * 10 + 3 * 100 + 4 * 50);
}

TEST(ReferenceKernels, QuantizeRowsUsesAbsmaxOver127AndRoundsHalfToEven) {
  // Row 0: absmax 508 -> scale 4, x / 4: 10 -> 2.5 -> 2, 14 -> 3.5 -> 4 (half to even).
  const float x[] = {-508.0f, 10.0f, 14.0f, 0.0f, 0.0f, 0.0f};
  std::int8_t q[6];
  float scales[2];
  ASSERT_TRUE(quantize_rows(x, 2, 3, q, scales).is_ok());
  EXPECT_EQ(scales[0], 4.0f);
  EXPECT_EQ(q[0], -127);
  EXPECT_EQ(q[1], 2);
  EXPECT_EQ(q[2], 4);
  EXPECT_EQ(scales[1], 0.0f);  // an all-zero row
  EXPECT_EQ(q[3], 0);
}

TEST(ReferenceKernels, LayerNormNormalizesEachRow) {
  const float x[] = {1.0f, 2.0f, 3.0f, 4.0f};
  const float gamma[] = {1.0f, 1.0f, 2.0f, 2.0f};
  const float beta[] = {0.0f, 0.0f, 0.0f, 1.0f};
  float y[4];
  ASSERT_TRUE(layer_norm(x, 1, 4, gamma, beta, 1e-5f, y).is_ok());
  // mean 2.5, var 1.25
  const float s = 1.0f / std::sqrt(1.25f + 1e-5f);
  EXPECT_NEAR(y[0], -1.5f * s, 1e-6f);
  EXPECT_NEAR(y[1], -0.5f * s, 1e-6f);
  EXPECT_NEAR(y[2], 2.0f * 0.5f * s, 1e-6f);
  EXPECT_NEAR(y[3], 2.0f * 1.5f * s + 1.0f, 1e-6f);
}

TEST(ReferenceKernels, GeluErfAndTanhMatchKnownValues) {
  const float x[] = {-1.0f, 0.0f, 1.0f, 3.0f};
  float erf_y[4], tanh_y[4];
  ASSERT_TRUE(gelu(x, 4, GeluApproximation::kErf, erf_y).is_ok());
  ASSERT_TRUE(gelu(x, 4, GeluApproximation::kTanh, tanh_y).is_ok());
  // torch.nn.functional.gelu(torch.tensor([-1., 0., 1., 3.])) and approximate="tanh".
  EXPECT_NEAR(erf_y[0], -0.15865525f, 1e-6f);
  EXPECT_EQ(erf_y[1], 0.0f);
  EXPECT_NEAR(erf_y[2], 0.84134475f, 1e-6f);
  EXPECT_NEAR(erf_y[3], 2.99595031f, 1e-6f);
  EXPECT_NEAR(tanh_y[0], -0.15880801f, 1e-6f);
  EXPECT_NEAR(tanh_y[2], 0.84119199f, 1e-6f);
  EXPECT_NEAR(tanh_y[3], 2.99636261f, 1e-6f);
}

TEST(ReferenceKernels, SoftmaxIsShiftInvariantAndSumsToOne) {
  const float x[] = {0.0f, std::log(3.0f), 1000.0f, 1000.0f + std::log(3.0f)};
  float y[4];
  ASSERT_TRUE(softmax(x, 2, 2, y).is_ok());
  EXPECT_NEAR(y[0], 0.25f, 1e-6f);
  EXPECT_NEAR(y[1], 0.75f, 1e-6f);
  // No overflow at 1000; the float sum 1000 + ln 3 is not exactly ln 3 above 1000.
  const double gap = static_cast<double>(x[3]) - static_cast<double>(x[2]);
  EXPECT_NEAR(y[2], 1.0 / (1.0 + std::exp(gap)), 1e-6);
  EXPECT_NEAR(y[3], 1.0 / (1.0 + std::exp(-gap)), 1e-6);
}

TEST(ReferenceKernels, AttentionStepWeighsCachedValuesBySoftmaxOfScaledScores) {
  // 2 heads, head_dim 4 (scale 1/2), max_len 3, length 2.
  AttentionStepShape shape{2, 4, 3, 2};
  std::vector<float> k(2 * 3 * 4, 99.0f), v(2 * 3 * 4, 99.0f);  // 99: unused slot (position 2)
  const float q[] = {2, 0, 0, 0, 0, 0, 0, 0};
  auto at = [](int h, int p) { return (h * 3 + p) * 4; };
  for (int d = 0; d < 4; ++d) {
    k[at(0, 0) + d] = 0.0f;
    k[at(0, 1) + d] = 0.0f;
    v[at(0, 0) + d] = 1.0f;
    v[at(0, 1) + d] = 3.0f;
    k[at(1, 0) + d] = 0.0f;
    k[at(1, 1) + d] = 0.0f;
    v[at(1, 0) + d] = d;
    v[at(1, 1) + d] = -d;
  }
  k[at(0, 1)] = std::log(3.0f);  // score_1 = 2 * ln3 / 2 = ln 3 -> weights 1/4, 3/4
  float scores[3], out[8];
  ASSERT_TRUE(attention_step(shape, q, k.data(), v.data(), scores, out).is_ok());
  for (int d = 0; d < 4; ++d) EXPECT_NEAR(out[d], 0.25f * 1 + 0.75f * 3, 1e-5f);
  for (int d = 0; d < 4; ++d) EXPECT_NEAR(out[4 + d], 0.5f * d - 0.5f * d, 1e-6f);
  shape.length = 4;
  EXPECT_EQ(attention_step(shape, q, k.data(), v.data(), scores, out).code(),
            StatusCode::kOutOfRange);
}

TEST(ReferenceKernels, EmbeddingLookupCopiesRowsAndRejectsOutOfRangeIds) {
  const float table[] = {0, 1, 10, 11, 20, 21};
  const std::int32_t ids[] = {2, 0};
  float out[4];
  ASSERT_TRUE(embedding_lookup(table, 3, 2, ids, 2, out).is_ok());
  EXPECT_EQ(out[0], 20);
  EXPECT_EQ(out[1], 21);
  EXPECT_EQ(out[2], 0);
  EXPECT_EQ(out[3], 1);
  const std::int8_t qtable[] = {1, -2, 3, 4};
  const float qscales[] = {0.5f, 2.0f};
  const std::int32_t qids[] = {1};
  ASSERT_TRUE(embedding_lookup(qtable, qscales, 2, 2, qids, 1, out).is_ok());
  EXPECT_EQ(out[0], 6.0f);
  EXPECT_EQ(out[1], 8.0f);
  const std::int32_t bad[] = {0, 3};
  const Status status = embedding_lookup(table, 3, 2, bad, 2, out);
  EXPECT_EQ(status.code(), StatusCode::kOutOfRange);
  EXPECT_NE(std::string(status.message()).find("ids[1] = 3"), std::string::npos)
      << status.message();
}

TEST(ReferenceKernels, UpsampleRepeatsEachTimeStepTwice) {
  const float x[] = {1, 2, 3, 4};  // time 2, channels 2
  float y[8];
  ASSERT_TRUE(upsample_nearest2x(x, 2, 2, y).is_ok());
  const float expected[] = {1, 2, 1, 2, 3, 4, 3, 4};
  for (int i = 0; i < 8; ++i) EXPECT_EQ(y[i], expected[i]);
  const std::int8_t xq[] = {-5, 7};
  std::int8_t yq[4];
  ASSERT_TRUE(upsample_nearest2x(xq, 2, 1, yq).is_ok());
  EXPECT_EQ(yq[0], -5);
  EXPECT_EQ(yq[1], -5);
  EXPECT_EQ(yq[2], 7);
  EXPECT_EQ(yq[3], 7);
}

TEST(ReferenceKernels, ReluClampsAtZeroAndAtTheZeroPoint) {
  const float x[] = {-1.0f, 0.5f};
  float y[2];
  ASSERT_TRUE(relu(x, 2, y).is_ok());
  EXPECT_EQ(y[0], 0.0f);
  EXPECT_EQ(y[1], 0.5f);
  const std::int8_t xq[] = {-10, -3, 4};
  std::int8_t yq[3];
  ASSERT_TRUE(relu(xq, 3, -3, yq).is_ok());
  EXPECT_EQ(yq[0], -3);
  EXPECT_EQ(yq[1], -3);
  EXPECT_EQ(yq[2], 4);
}

}  // namespace
}  // namespace t2mx::kernels
