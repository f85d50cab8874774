// Int8LayerCore: what LinearInt8 and Conv1dInt8 share once a fast backend is chosen: the
// weights packed for t2mx's own micro-kernels (int8_gemm_kernel.h) with their per-channel
// tables, or an XNNPACK qc8 operator; and the threaded run over caller buffers. Internal to
// runtime/kernels (the public types are linear_int8.h and conv1d_int8.h).
#pragma once

#include <cstdint>
#include <optional>

#include "platform/thread_pool.h"
#include "runtime/core/result.h"
#include "runtime/kernels/aligned_buffer.h"
#include "runtime/kernels/dispatch.h"
#include "runtime/kernels/int8_gemm_kernel.h"
#include "runtime/kernels/int8_layer_spec.h"
#include "runtime/kernels/xnnpack/qc8_convolution.h"

namespace t2mx::kernels {

class Int8LayerCore {
 public:
  // `conv` holds geometry, weights and (static input) quantization; a linear layer is a
  // one-tap conv. dynamic_input: per-row scales at run time, zero point 0, fp32 `bias`.
  // `backend` is an own-kernel backend or kXnnpack (the caller resolved kAuto).
  static Result<Int8LayerCore> create(const Conv1dInt8Spec& conv, bool dynamic_input,
                                      const float* bias, Int8Backend backend);

  // input_rows rows of x -> output_rows rows of y (float or int8 per the spec's output).
  // row_scales: dynamic input only. Arguments were checked by the caller. No allocation
  // (XNNPACK conv: see qc8_convolution.h).
  Status run(const std::int8_t* x, int input_rows, int output_rows, const float* row_scales,
             void* y, platform::ThreadPool* pool) const;

  // fp32 output rows [0, rows) of output blocks [block_begin, block_end) (16 channels each), on
  // the calling thread, for callers that put several layers' blocks in one dispatch (own
  // kernels only; not for XNNPACK).
  void run_blocks(const std::int8_t* x, int rows, const float* row_scales, float* y,
                  int block_begin, int block_end) const;
  int blocks() const { return gemm_.blocks; }

  Int8Backend backend() const { return backend_; }

 private:
  Int8LayerCore() = default;

  Int8Backend backend_ = Int8Backend::kReference;
  Conv1dInt8Spec conv_;
  bool linear_ = true;  // one tap, stride 1, no padding: XNNPACK runs it as batch = rows
  Int8GemmKernel kernel_ = nullptr;
  PackedInt8Gemm gemm_;
  AlignedBuffer storage_;  // packed weights, then the per-channel tables, then the zero row
  const std::int8_t* zero_row_ = nullptr;
  std::optional<xnnpack::XnnpackQc8Convolution> xnnpack_;
};

}  // namespace t2mx::kernels
