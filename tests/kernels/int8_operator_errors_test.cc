// Bad specs and bad run arguments come back as a Status naming the field, never a crash.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "runtime/kernels/conv1d_int8.h"
#include "runtime/kernels/linear_int8.h"

namespace t2mx::kernels {
namespace {

bool mentions(const Status& status, const char* text) {
  return std::string(status.message()).find(text) != std::string::npos;
}

struct SmallLinear {
  std::int8_t weights[6] = {1, 2, 3, 4, 5, 6};
  float scales[2] = {0.1f, 0.2f};
  LinearInt8Spec spec() const {
    LinearInt8Spec s;
    s.in_features = 3;
    s.out_features = 2;
    s.weights = weights;
    s.weight_scales = scales;
    return s;
  }
};

TEST(Int8OperatorErrors, WeightOfMinus128IsRejectedWithItsIndex) {
  SmallLinear layer;
  layer.weights[4] = -128;
  auto op = LinearInt8::create(layer.spec());
  ASSERT_FALSE(op.ok());
  EXPECT_EQ(op.status().code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(mentions(op.status(), "weights[1][1] = -128")) << op.status().message();
}

TEST(Int8OperatorErrors, NonPositiveScaleIsRejectedWithItsIndex) {
  SmallLinear layer;
  layer.scales[1] = 0.0f;
  auto op = LinearInt8::create(layer.spec());
  ASSERT_FALSE(op.ok());
  EXPECT_TRUE(mentions(op.status(), "weight_scales[1]")) << op.status().message();
}

TEST(Int8OperatorErrors, Int8OutputWithDynamicInputIsRejected) {
  SmallLinear layer;
  LinearInt8Spec spec = layer.spec();
  spec.output = OutputType::kInt8;
  spec.output_scale = 1.0f;
  auto op = LinearInt8::create(spec);
  ASSERT_FALSE(op.ok());
  EXPECT_TRUE(mentions(op.status(), "linear.output")) << op.status().message();
}

TEST(Int8OperatorErrors, XnnpackBackendRejectsFloatOutput) {
  SmallLinear layer;
  LinearInt8Spec spec = layer.spec();
  spec.input = InputQuantization::kStaticPerTensor;
  spec.input_scale = 0.5f;
  auto op = LinearInt8::create(spec, Int8Backend::kXnnpack);
  ASSERT_FALSE(op.ok());
  EXPECT_TRUE(mentions(op.status(), "xnnpack")) << op.status().message();
}

TEST(Int8OperatorErrors, ReductionTooLongForExactInt32IsRejected) {
  std::vector<std::int8_t> weights(65537, 1);
  const float scale = 1.0f;
  LinearInt8Spec spec;
  spec.in_features = 65537;
  spec.out_features = 1;
  spec.weights = weights.data();
  spec.weight_scales = &scale;
  auto op = LinearInt8::create(spec);
  ASSERT_FALSE(op.ok());
  EXPECT_TRUE(mentions(op.status(), "in_features = 65537")) << op.status().message();
}

TEST(Int8OperatorErrors, RunChecksRowsScalesAndOutputType) {
  SmallLinear layer;
  auto op = LinearInt8::create(layer.spec());
  ASSERT_TRUE(op.ok()) << op.status().message();
  std::vector<std::int8_t> x(3 + kInt8InputPaddingBytes, 1);
  float scale = 1.0f, y[2];
  std::int8_t y8[2];
  EXPECT_TRUE(mentions(op->run(x.data(), nullptr, 1, y, nullptr), "row_scales"));
  EXPECT_TRUE(mentions(op->run(x.data(), &scale, 0, y, nullptr), "rows = 0"));
  EXPECT_TRUE(mentions(op->run(nullptr, &scale, 1, y, nullptr), "x is null"));
  EXPECT_EQ(op->run(x.data(), 1, y8, nullptr).code(), StatusCode::kFailedPrecondition);
  ASSERT_TRUE(op->run(x.data(), &scale, 1, y, nullptr).is_ok());
  EXPECT_FLOAT_EQ(y[0], (1 + 2 + 3) * 0.1f);
  EXPECT_FLOAT_EQ(y[1], (4 + 5 + 6) * 0.2f);
}

TEST(Int8OperatorErrors, ConvRejectsBadGeometryAndTooShortInput) {
  const std::int8_t w[3] = {1, 1, 1};
  const float s[1] = {1.0f};
  Conv1dInt8Spec spec;
  spec.in_channels = 1;
  spec.out_channels = 1;
  spec.kernel_size = 3;
  spec.dilation = 0;
  spec.weights = w;
  spec.weight_scales = s;
  spec.input_scale = 1.0f;
  spec.output_scale = 1.0f;
  auto bad = Conv1dInt8::create(spec);
  ASSERT_FALSE(bad.ok());
  EXPECT_TRUE(mentions(bad.status(), "dilation = 0")) << bad.status().message();
  spec.dilation = 2;
  auto op = Conv1dInt8::create(spec);
  ASSERT_TRUE(op.ok()) << op.status().message();
  std::vector<std::int8_t> x(4 + kInt8InputPaddingBytes, 0), y(4);
  EXPECT_TRUE(mentions(op->run(x.data(), 4, y.data(), nullptr), "in_time = 4")) << "span is 5";
  EXPECT_TRUE(op->run(x.data(), 1, y.data(), nullptr).code() == StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace t2mx::kernels
