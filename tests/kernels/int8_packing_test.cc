// The packed weight layout (int8_weight_packing.h): packing is lossless, its padding is zero,
// and a layer given pre-packed weights (as converted model files hold them, used in place)
// computes exactly what the same layer computes from row-major weights, on every backend.
#include "runtime/kernels/int8_weight_packing.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <random>
#include <tuple>
#include <vector>

#include "platform/thread_pool.h"
#include "runtime/kernels/conv1d_int8.h"
#include "runtime/kernels/dispatch.h"
#include "runtime/kernels/linear_int8.h"

namespace t2mx::kernels {
namespace {

std::vector<std::int8_t> random_int8(std::size_t n, int lo, std::mt19937& rng) {
  std::uniform_int_distribution<int> d(lo, 127);
  std::vector<std::int8_t> v(n);
  for (auto& e : v) e = static_cast<std::int8_t>(d(rng));
  return v;
}

// Packed weights at a 64-byte aligned address (as in a mapped model file), with 7 guard bytes
// after them that packing must leave untouched.
class PackedCopy {
 public:
  PackedCopy(const std::vector<std::int8_t>& weights, const PackedWeightShape& shape)
      : size_(shape.bytes() + 7),
        data_(static_cast<std::int8_t*>(std::aligned_alloc(64, (size_ + 63) / 64 * 64))) {
    std::memset(data_, 99, size_);
    pack_int8_weights(weights.data(), shape, data_);
  }
  ~PackedCopy() { std::free(data_); }
  PackedCopy(const PackedCopy&) = delete;
  PackedCopy& operator=(const PackedCopy&) = delete;
  const std::int8_t* data() const { return data_; }
  std::size_t size() const { return size_; }
  std::int8_t operator[](std::size_t i) const { return data_[i]; }

 private:
  std::size_t size_;
  std::int8_t* data_;
};

TEST(Int8WeightPacking, PackThenUnpackGivesTheWeightsBackAndPadsWithZeros) {
  std::mt19937 rng(5);
  for (PackedWeightShape shape : {PackedWeightShape{1, 1, 1}, PackedWeightShape{17, 1, 5},
                                  PackedWeightShape{33, 3, 37}, PackedWeightShape{16, 1, 64}}) {
    const std::size_t n = static_cast<std::size_t>(shape.out_channels) * shape.taps *
                          shape.in_channels;
    const std::vector<std::int8_t> weights = random_int8(n, -127, rng);
    const PackedCopy packed(weights, shape);
    EXPECT_EQ(shape.bytes() % 64, 0u);
    for (std::size_t k = shape.bytes(); k < packed.size(); ++k) EXPECT_EQ(packed[k], 99);
    std::vector<std::int8_t> back(n);
    unpack_int8_weights(packed.data(), shape, back.data());
    EXPECT_EQ(back, weights);
    // Every byte that is not a weight is zero padding: the packed sum equals the weights' sum.
    long packed_sum = 0, weight_sum = 0;
    for (std::size_t k = 0; k < shape.bytes(); ++k) packed_sum += std::abs(packed[k]);
    for (std::int8_t w : weights) weight_sum += std::abs(w);
    EXPECT_EQ(packed_sum, weight_sum);
    for (int o = 0; o < shape.out_channels; ++o) {
      std::int32_t sum = 0;
      for (int j = 0; j < shape.taps; ++j)
        for (int i = 0; i < shape.in_channels; ++i)
          sum += weights[(static_cast<std::size_t>(o) * shape.taps + j) * shape.in_channels + i];
      ASSERT_EQ(packed_int8_channel_sum(packed.data(), shape, o), sum) << "channel " << o;
    }
  }
}

class PackedWeightsParity : public ::testing::TestWithParam<Int8Backend> {
 protected:
  void SetUp() override {
    if (!int8_backend_available(GetParam()))
      GTEST_SKIP() << int8_backend_name(GetParam()) << " is not available on this CPU/build";
  }
};

TEST_P(PackedWeightsParity, PackedLinearComputesWhatRowMajorComputes) {
  std::mt19937 rng(6);
  platform::ThreadPool two(2);
  const bool xnnpack = GetParam() == Int8Backend::kXnnpack;
  for (auto [in, out, rows] : {std::tuple{37, 29, 3}, std::tuple{5, 17, 1}, {130, 33, 4}}) {
    const std::vector<std::int8_t> weights =
        random_int8(static_cast<std::size_t>(in) * out, -127, rng);
    const PackedCopy packed(weights, {out, 1, in});
    std::vector<float> scales(out), bias(out);
    for (int o = 0; o < out; ++o) scales[o] = 0.001f * (o + 1), bias[o] = 0.1f * o - 1.0f;
    LinearInt8Spec spec;
    spec.in_features = in;
    spec.out_features = out;
    spec.weights = weights.data();
    spec.weight_scales = scales.data();
    if (xnnpack) {  // XNNPACK serves static input with int8 output only
      spec.input = InputQuantization::kStaticPerTensor;
      spec.input_scale = 0.02f;
      spec.output = OutputType::kInt8;
      spec.output_scale = 0.05f;
    } else {
      spec.bias = bias.data();
    }
    LinearInt8Spec packed_spec = spec;
    packed_spec.weights = packed.data();
    packed_spec.weights_packed = true;
    auto row_major = LinearInt8::create(spec, GetParam());
    auto in_place = LinearInt8::create(packed_spec, GetParam());
    ASSERT_TRUE(row_major.ok() && in_place.ok())
        << row_major.status().message() << in_place.status().message();
    std::vector<std::int8_t> x = random_int8(static_cast<std::size_t>(rows) * in + 16, -127, rng);
    std::vector<float> row_scales(rows, 0.03f);
    if (xnnpack) {
      std::vector<std::int8_t> a(static_cast<std::size_t>(rows) * out), b(a.size());
      ASSERT_TRUE(row_major->run(x.data(), rows, a.data(), &two).is_ok());
      ASSERT_TRUE(in_place->run(x.data(), rows, b.data(), &two).is_ok());
      EXPECT_EQ(a, b);
    } else {
      std::vector<float> a(static_cast<std::size_t>(rows) * out), b(a.size());
      ASSERT_TRUE(row_major->run(x.data(), row_scales.data(), rows, a.data(), &two).is_ok());
      ASSERT_TRUE(in_place->run(x.data(), row_scales.data(), rows, b.data(), nullptr).is_ok());
      EXPECT_EQ(a, b) << "in=" << in << " out=" << out;
    }
  }
}

TEST_P(PackedWeightsParity, PackedConvComputesWhatRowMajorComputes) {
  std::mt19937 rng(7);
  const int in = 11, out = 19, kernel = 3, dilation = 2, time = 9;
  const std::vector<std::int8_t> weights =
      random_int8(static_cast<std::size_t>(out) * kernel * in, -127, rng);
  const PackedCopy packed(weights, {out, kernel, in});
  std::vector<float> scales(out, 0.004f);
  Conv1dInt8Spec spec;
  spec.in_channels = in;
  spec.out_channels = out;
  spec.kernel_size = kernel;
  spec.dilation = dilation;
  spec.padding = dilation;
  spec.weights = weights.data();
  spec.weight_scales = scales.data();
  spec.input_scale = 0.02f;
  spec.input_zero_point = 3;
  spec.output = OutputType::kInt8;
  spec.output_scale = 0.04f;
  Conv1dInt8Spec packed_spec = spec;
  packed_spec.weights = packed.data();
  packed_spec.weights_packed = true;
  auto row_major = Conv1dInt8::create(spec, GetParam());
  auto in_place = Conv1dInt8::create(packed_spec, GetParam());
  ASSERT_TRUE(row_major.ok() && in_place.ok());
  const std::vector<std::int8_t> x = random_int8(static_cast<std::size_t>(time) * in + 16, -128, rng);
  std::vector<std::int8_t> a(static_cast<std::size_t>(row_major->output_length(time)) * out),
      b(a.size());
  ASSERT_TRUE(row_major->run(x.data(), time, a.data(), nullptr).is_ok());
  ASSERT_TRUE(in_place->run(x.data(), time, b.data(), nullptr).is_ok());
  EXPECT_EQ(a, b);
}

INSTANTIATE_TEST_SUITE_P(Backends, PackedWeightsParity,
                         ::testing::Values(Int8Backend::kReference, Int8Backend::kAvx2,
                                           Int8Backend::kAvx512Vnni, Int8Backend::kNeonDotprod,
                                           Int8Backend::kNeon, Int8Backend::kXnnpack),
                         [](const ::testing::TestParamInfo<Int8Backend>& info) {
                           return std::string(int8_backend_name(info.param));
                         });

}  // namespace
}  // namespace t2mx::kernels
