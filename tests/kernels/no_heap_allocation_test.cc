// Running kernels touches no heap: LinearInt8 / Conv1dInt8 run() on every available backend,
// on the calling thread and through a 2-thread pool, and the fp32 kernels. (XNNPACK's
// convolution rebuilds its indirection buffer when the input length changes, so the conv
// check runs once to warm up, as a streaming decoder with a fixed window does.)
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "platform/thread_pool.h"
#include "runtime/kernels/conv1d_int8.h"
#include "runtime/kernels/dispatch.h"
#include "runtime/kernels/kernels.h"
#include "runtime/kernels/linear_int8.h"
#include "tests/support/allocation_counter.h"

namespace t2mx::kernels {
namespace {

constexpr Int8Backend kBackends[] = {Int8Backend::kReference, Int8Backend::kAvx2,
                                     Int8Backend::kAvx512Vnni, Int8Backend::kNeonDotprod,
                                     Int8Backend::kNeon,      Int8Backend::kXnnpack};

TEST(NoHeapAllocation, LinearRunAllocatesNothingOnAnyBackend) {
  const int in = 67, out = 45, rows = 3;
  std::vector<std::int8_t> w(in * out, 3), x(in * rows + kInt8InputPaddingBytes, -2),
      y8(out * rows);
  std::vector<float> scales(out, 0.01f), row_scales(rows, 0.1f), y(out * rows);
  std::vector<std::int32_t> bias_q(out, 5);
  platform::ThreadPool two(2);
  for (Int8Backend backend : kBackends) {
    if (!int8_backend_available(backend)) continue;
    SCOPED_TRACE(int8_backend_name(backend));
    LinearInt8Spec spec;
    spec.in_features = in;
    spec.out_features = out;
    spec.weights = w.data();
    spec.weight_scales = scales.data();
    spec.input = InputQuantization::kStaticPerTensor;
    spec.input_scale = 0.1f;
    spec.bias_q = bias_q.data();
    spec.output = OutputType::kInt8;
    spec.output_scale = 0.2f;
    auto op = LinearInt8::create(spec, backend);
    ASSERT_TRUE(op.ok()) << op.status().message();
    Status status;
    EXPECT_NO_HEAP_ALLOCATION(status = op->run(x.data(), rows, y8.data(), nullptr));
    EXPECT_TRUE(status.is_ok()) << status.message();
    EXPECT_NO_HEAP_ALLOCATION(status = op->run(x.data(), rows, y8.data(), &two));
    EXPECT_TRUE(status.is_ok()) << status.message();
    if (backend == Int8Backend::kXnnpack) continue;  // no dynamic per-row mode there
    LinearInt8Spec dynamic;
    dynamic.in_features = in;
    dynamic.out_features = out;
    dynamic.weights = w.data();
    dynamic.weight_scales = scales.data();
    auto op_f = LinearInt8::create(dynamic, backend);
    ASSERT_TRUE(op_f.ok()) << op_f.status().message();
    EXPECT_NO_HEAP_ALLOCATION(status =
                                  op_f->run(x.data(), row_scales.data(), rows, y.data(), &two));
    EXPECT_TRUE(status.is_ok()) << status.message();
  }
}

TEST(NoHeapAllocation, Conv1dRunAllocatesNothingOnceWarm) {
  const int in = 19, out = 23, time = 12;
  std::vector<std::int8_t> w(in * out * 3, -1), x(in * time + kInt8InputPaddingBytes, 4),
      y(out * time);
  std::vector<float> scales(out, 0.02f);
  for (Int8Backend backend : kBackends) {
    if (!int8_backend_available(backend)) continue;
    SCOPED_TRACE(int8_backend_name(backend));
    Conv1dInt8Spec spec;
    spec.in_channels = in;
    spec.out_channels = out;
    spec.kernel_size = 3;
    spec.dilation = 3;
    spec.padding = 3;
    spec.weights = w.data();
    spec.weight_scales = scales.data();
    spec.input_scale = 0.1f;
    spec.output_scale = 0.3f;
    auto op = Conv1dInt8::create(spec, backend);
    ASSERT_TRUE(op.ok()) << op.status().message();
    ASSERT_TRUE(op->run(x.data(), time, y.data(), nullptr).is_ok());
    Status status;
    EXPECT_NO_HEAP_ALLOCATION(status = op->run(x.data(), time, y.data(), nullptr));
    EXPECT_TRUE(status.is_ok()) << status.message();
  }
}

TEST(NoHeapAllocation, Fp32KernelsAllocateNothing) {
  const int rows = 2, cols = 33;
  std::vector<float> x(rows * cols, 0.5f), y(rows * cols), gamma(cols, 1.0f), beta(cols, 0.0f),
      scales(rows);
  std::vector<std::int8_t> q(rows * cols), y8(2 * rows * cols);
  std::vector<float> k(2 * 5 * 8, 0.1f), v(2 * 5 * 8, 0.2f), scores(5), att(16),
      up(2 * rows * cols);
  const std::int32_t ids[] = {1, 0};
  Status s[9];
  EXPECT_NO_HEAP_ALLOCATION({
    s[0] = quantize_rows(x.data(), rows, cols, q.data(), scales.data());
    s[1] = layer_norm(x.data(), rows, cols, gamma.data(), beta.data(), 1e-5f, y.data());
    s[2] = gelu(x.data(), rows * cols, GeluApproximation::kErf, y.data());
    s[3] = softmax(x.data(), rows, cols, y.data());
    s[4] = attention_step(AttentionStepShape{2, 8, 5, 3}, x.data(), k.data(), v.data(),
                          scores.data(), att.data());
    s[5] = embedding_lookup(x.data(), rows, cols, ids, 2, y.data());
    s[6] = upsample_nearest2x(x.data(), rows, cols, up.data());
    s[7] = upsample_nearest2x(q.data(), rows, cols, y8.data());
    s[8] = relu(x.data(), rows * cols, y.data());
  });
  for (const Status& status : s) EXPECT_TRUE(status.is_ok()) << status.message();
}

}  // namespace
}  // namespace t2mx::kernels
