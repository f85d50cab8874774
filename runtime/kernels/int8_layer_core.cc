// Packing and threaded run of int8 layers (see int8_layer_core.h).
#include "runtime/kernels/int8_layer_core.h"

#include <cstddef>
#include <cstring>

#include "runtime/kernels/int8_weight_packing.h"
#include "runtime/kernels/reference/requantize.h"

namespace t2mx::kernels {
namespace {

std::size_t round_up(std::size_t v, std::size_t m) {
  return (v + m - 1) / m * m;
}

}  // namespace

Result<Int8LayerCore> Int8LayerCore::create(const Conv1dInt8Spec& conv, bool dynamic_input,
                                            const float* bias, Int8Backend backend) {
  Int8LayerCore core;
  core.backend_ = backend;
  core.conv_ = conv;
  core.linear_ = conv.kernel_size == 1 && conv.stride == 1 && conv.padding == 0;
  if (backend == Int8Backend::kXnnpack) {
    if (dynamic_input) {
      return Status::error(StatusCode::kInvalidArgument,
                           "backend xnnpack: needs static per-tensor input (no per-row scales)");
    }
    T2MX_ASSIGN_OR_RETURN(auto op, xnnpack::XnnpackQc8Convolution::create(conv));
    core.xnnpack_.emplace(std::move(op));
    return core;
  }
  core.kernel_ = int8_gemm_kernel(backend);
  if (core.kernel_ == nullptr) {
    return Status::error(StatusCode::kFailedPrecondition,
                         "backend %s: not available on this CPU/build", int8_backend_name(backend));
  }

  const int out = conv.out_channels, in = conv.in_channels, taps = conv.kernel_size;
  const PackedWeightShape shape{out, taps, in};
  const int blocks = shape.blocks();
  const int groups = shape.groups();
  const std::size_t padded_out = static_cast<std::size_t>(blocks) * kGemmBlockOutputs;
  // Weights already in the kernels' layout (a converted model file) are used in place; only
  // row-major weights are packed into storage the operator owns.
  const std::size_t weight_bytes = conv.weights_packed ? 0 : shape.bytes();
  const std::size_t table_bytes = round_up(padded_out * 4, 64);
  const std::size_t zero_row_bytes =
      round_up(static_cast<std::size_t>(groups) * 4 + kInt8InputPaddingBytes, 64);
  T2MX_ASSIGN_OR_RETURN(core.storage_,
                        AlignedBuffer::allocate(weight_bytes + 4 * table_bytes + zero_row_bytes));
  auto* base = static_cast<unsigned char*>(core.storage_.data());
  const std::int8_t* packed = conv.weights;
  if (!conv.weights_packed) {
    auto* own = reinterpret_cast<std::int8_t*>(base);
    pack_int8_weights(conv.weights, shape, own);
    packed = own;
  }
  auto* acc_offset = reinterpret_cast<std::int32_t*>(base + weight_bytes);
  auto* sums = reinterpret_cast<std::int32_t*>(base + weight_bytes + table_bytes);
  auto* multiplier = reinterpret_cast<float*>(base + weight_bytes + 2 * table_bytes);
  auto* bias_table = reinterpret_cast<float*>(base + weight_bytes + 3 * table_bytes);
  auto* zero_row = reinterpret_cast<std::int8_t*>(base + weight_bytes + 4 * table_bytes);

  const std::int32_t zp = dynamic_input ? 0 : conv.input_zero_point;
  for (int o = 0; o < out; ++o) {
    const std::int32_t sum = packed_int8_channel_sum(packed, shape, o);
    sums[o] = sum;
    acc_offset[o] = (conv.bias_q != nullptr ? conv.bias_q[o] : 0) - zp * sum;
    if (conv.output == OutputType::kInt8) {
      multiplier[o] = reference::int8_output_multiplier(conv.input_scale, conv.weight_scales[o],
                                                        conv.output_scale);
    } else {
      multiplier[o] =
          dynamic_input ? conv.weight_scales[o] : conv.input_scale * conv.weight_scales[o];
    }
    if (bias != nullptr) bias_table[o] = bias[o];
  }
  std::memset(zero_row, static_cast<std::int8_t>(zp), zero_row_bytes);

  core.gemm_.weights = packed;
  core.gemm_.out_channels = out;
  core.gemm_.blocks = blocks;
  core.gemm_.taps = taps;
  core.gemm_.groups = groups;
  core.gemm_.acc_offset = acc_offset;
  core.gemm_.weight_sums = sums;
  core.gemm_.out_multiplier = multiplier;
  core.gemm_.bias = bias != nullptr ? bias_table : nullptr;
  core.zero_row_ = zero_row;
  return core;
}

Status Int8LayerCore::run(const std::int8_t* x, int input_rows, int output_rows,
                          const float* row_scales, void* y, platform::ThreadPool* pool) const {
  if (xnnpack_.has_value()) {
    auto* y8 = static_cast<std::int8_t*>(y);
    return linear_ ? xnnpack_->run(x, /*batch=*/output_rows, /*width=*/1, y8, pool)
                   : xnnpack_->run(x, /*batch=*/1, /*width=*/input_rows, y8, pool);
  }
  GemmRowSource rows;
  rows.base = x;
  rows.row_bytes = static_cast<std::size_t>(conv_.in_channels);
  rows.input_rows = input_rows;
  rows.stride = conv_.stride;
  rows.dilation = conv_.dilation;
  rows.padding = conv_.padding;
  rows.zero_row = zero_row_;
  GemmOutput output;
  output.int8 = conv_.output == OutputType::kInt8;
  output.row_scales = row_scales;
  output.zero_point = conv_.output_zero_point;
  output.data = y;

  const PackedInt8Gemm& gemm = gemm_;
  const Int8GemmKernel kernel = kernel_;
  if (pool == nullptr) {
    kernel(gemm, rows, output, 0, output_rows, 0, gemm.blocks);
  } else if (gemm.blocks >= pool->num_threads()) {
    // Split output channels: each thread streams its own contiguous part of the weights.
    pool->parallel_for_per_thread(
        static_cast<std::size_t>(gemm.blocks), 1, [&](std::size_t b0, std::size_t b1) {
          kernel(gemm, rows, output, 0, output_rows, static_cast<int>(b0), static_cast<int>(b1));
        });
  } else {
    pool->parallel_for_per_thread(
        static_cast<std::size_t>(output_rows), 4, [&](std::size_t r0, std::size_t r1) {
          kernel(gemm, rows, output, static_cast<int>(r0), static_cast<int>(r1), 0, gemm.blocks);
        });
  }
  return Status::success();
}

}  // namespace t2mx::kernels
