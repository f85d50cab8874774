// XNNPACK's f32 convolution as the decoders' conv1d: parity with a plain-loop conv1d on random
// inputs at odd sizes, and the routing allocator that puts an operator in a caller's region:
// measured bytes are the region it needs, one byte less fails cleanly, and running a set-up
// operator allocates nothing (XNNPACK's lifecycle: create and setup allocate, run does not).
#include "runtime/kernels/xnnpack/f32_convolution.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <memory>
#include <optional>
#include <random>
#include <vector>

#include "runtime/kernels/xnnpack/xnnpack_memory.h"
#include "tests/support/allocation_counter.h"

namespace t2mx::kernels::xnnpack {
namespace {

struct Conv {
  F32Conv1dSpec spec;
  std::vector<float> weights, bias;
};

Conv random_conv(int in, int out, int kernel, int dilation, bool with_bias, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> d(0.0f, 0.3f);
  Conv c;
  c.weights.resize(static_cast<std::size_t>(out) * kernel * in);
  for (float& w : c.weights) w = d(rng);
  if (with_bias) {
    c.bias.resize(static_cast<std::size_t>(out));
    for (float& b : c.bias) b = d(rng);
  }
  c.spec.in_channels = in;
  c.spec.out_channels = out;
  c.spec.kernel_size = kernel;
  c.spec.dilation = dilation;
  c.spec.weights = c.weights.data();
  c.spec.bias = with_bias ? c.bias.data() : nullptr;
  return c;
}

// y[t][o] = bias[o] + sum_j sum_i x[t + j * dilation][i] * w[o][j][i], in double.
std::vector<double> plain_conv1d(const F32Conv1dSpec& s, const std::vector<float>& x, int width) {
  const int outputs = width - s.span() + 1;
  std::vector<double> y(static_cast<std::size_t>(outputs) * s.out_channels);
  for (int t = 0; t < outputs; ++t) {
    for (int o = 0; o < s.out_channels; ++o) {
      double acc = s.bias != nullptr ? s.bias[o] : 0.0;
      for (int j = 0; j < s.kernel_size; ++j) {
        for (int i = 0; i < s.in_channels; ++i) {
          acc += double(x[static_cast<std::size_t>(t + j * s.dilation) * s.in_channels + i]) *
                 s.weights[(static_cast<std::size_t>(o) * s.kernel_size + j) * s.in_channels + i];
        }
      }
      y[static_cast<std::size_t>(t) * s.out_channels + o] = acc;
    }
  }
  return y;
}

TEST(XnnpackF32Convolution, MatchesThePlainConv1dAtOddSizes) {
  struct Shape {
    int in, out, kernel, dilation, width;
    bool bias;
  };
  for (const Shape& sh :
       {Shape{1, 1, 1, 1, 1, false}, Shape{13, 7, 3, 1, 9, true}, Shape{17, 33, 3, 3, 11, true},
        Shape{31, 5, 3, 9, 23, false}, Shape{64, 19, 1, 1, 5, true}, Shape{5, 67, 3, 1, 3, true}}) {
    Conv c = random_conv(sh.in, sh.out, sh.kernel, sh.dilation, sh.bias,
                         static_cast<std::uint32_t>(sh.in * 100 + sh.out));
    auto op = XnnpackF32Convolution::create(c.spec);
    ASSERT_TRUE(op.ok()) << op.status().message();
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-2.0f, 2.0f);
    std::vector<float> x(static_cast<std::size_t>(sh.width) * sh.in);
    for (float& v : x) v = u(rng);
    const int outputs = sh.width - c.spec.span() + 1;
    std::vector<float> y(static_cast<std::size_t>(outputs) * sh.out);
    ASSERT_TRUE(op->setup(x.data(), sh.width, y.data(), nullptr).is_ok());
    // Run twice with new contents in the bound buffer: run() reads what is there now.
    for (int round = 0; round < 2; ++round) {
      if (round == 1) {
        for (float& v : x) v = u(rng);
      }
      ASSERT_TRUE(op->run(nullptr).is_ok());
      const std::vector<double> want = plain_conv1d(c.spec, x, sh.width);
      for (std::size_t k = 0; k < want.size(); ++k) {
        ASSERT_NEAR(y[k], want[k], 1e-5 * (1.0 + std::fabs(want[k])))
            << "in " << sh.in << " out " << sh.out << " k " << sh.kernel << " d " << sh.dilation
            << " at " << k << " round " << round;
      }
    }
  }
}

TEST(XnnpackF32Convolution, LivesInTheRegionItsMeasureAsksFor) {
  ASSERT_TRUE(require_routed_xnnpack_memory().is_ok());
  Conv c = random_conv(24, 40, 3, 3, true, 3);
  const int width = 2 * 3 + 4;
  std::vector<float> x(static_cast<std::size_t>(width) * 24, 0.5f), y(4 * 40);
  std::size_t need = 0;
  {
    XnnpackArenaScope measure(nullptr, 0);
    auto probe = XnnpackF32Convolution::create(c.spec);
    ASSERT_TRUE(probe.ok());
    ASSERT_TRUE(probe->setup(x.data(), width, y.data(), nullptr).is_ok());
    need = measure.plan_bytes();
  }
  // The packed weights alone are out x kernel x in floats.
  EXPECT_GE(need, sizeof(float) * 40 * 3 * 24);

  struct Free {
    void operator()(void* p) const { std::free(p); }
  };
  std::unique_ptr<void, Free> region(std::aligned_alloc(64, (need + 63) / 64 * 64));
  {  // One byte short: XNNPACK reports out of memory, nothing is written past the region.
    XnnpackArenaScope scope(region.get(), need - 1);
    auto op = XnnpackF32Convolution::create(c.spec);
    Status s = op.ok() ? op->setup(x.data(), width, y.data(), nullptr) : op.status();
    EXPECT_EQ(s.code(), StatusCode::kArenaExhausted) << s.message();
    EXPECT_TRUE(scope.exhausted());
  }
  std::optional<XnnpackF32Convolution> op;
  Status made = Status::error(StatusCode::kInternal, "create failed");
  std::size_t used = 0;
  EXPECT_NO_HEAP_ALLOCATION({
    XnnpackArenaScope scope(region.get(), need);
    auto created = XnnpackF32Convolution::create(c.spec);
    if (created.ok()) {
      op.emplace(std::move(created).value());
      made = op->setup(x.data(), width, y.data(), nullptr);
    }
    used = scope.plan_bytes();
  });
  ASSERT_TRUE(made.is_ok()) << made.message();
  EXPECT_EQ(used, need);
  Status ran;
  EXPECT_NO_HEAP_ALLOCATION({ ran = op->run(nullptr); });
  ASSERT_TRUE(ran.is_ok());
  const std::vector<double> want = plain_conv1d(c.spec, x, width);
  for (std::size_t k = 0; k < want.size(); ++k) ASSERT_NEAR(y[k], want[k], 1e-4);
}

TEST(XnnpackF32Convolution, BadSpecsAndOrderGetAClearStatus) {
  Conv c = random_conv(4, 4, 3, 1, false, 1);
  F32Conv1dSpec bad = c.spec;
  bad.kernel_size = 0;
  EXPECT_EQ(XnnpackF32Convolution::create(bad).status().code(), StatusCode::kInvalidArgument);
  bad = c.spec;
  bad.weights = nullptr;
  EXPECT_EQ(XnnpackF32Convolution::create(bad).status().code(), StatusCode::kInvalidArgument);
  auto op = XnnpackF32Convolution::create(c.spec);
  ASSERT_TRUE(op.ok());
  EXPECT_EQ(op->run(nullptr).code(), StatusCode::kFailedPrecondition);
  std::vector<float> x(2 * 4), y(4);
  EXPECT_EQ(op->setup(x.data(), 2, y.data(), nullptr).code(), StatusCode::kInvalidArgument)
      << "a width shorter than the span";
}

}  // namespace
}  // namespace t2mx::kernels::xnnpack
