// XNNPACK qc8 convolution wrapper (see qc8_convolution.h).
#include "runtime/kernels/xnnpack/qc8_convolution.h"

#include <xnnpack.h>

#include "runtime/kernels/aligned_buffer.h"
#include "runtime/kernels/int8_weight_packing.h"
#include "runtime/kernels/xnnpack/xnnpack_memory.h"

namespace t2mx::kernels::xnnpack {

Result<XnnpackQc8Convolution> XnnpackQc8Convolution::create(const Conv1dInt8Spec& spec) {
  T2MX_RETURN_IF_ERROR(validate_conv1d_spec(spec));
  if (spec.output != OutputType::kInt8) {
    return Status::error(
        StatusCode::kInvalidArgument,
        "xnnpack qc8 convolution: output must be int8 (fp32 output needs an own kernel)");
  }
  T2MX_RETURN_IF_ERROR(initialize_xnnpack());
  // XNNPACK packs its own copy from row-major weights; packed ones are unpacked for it first.
  const std::int8_t* weights = spec.weights;
  AlignedBuffer unpacked;
  if (spec.weights_packed) {
    const PackedWeightShape shape{spec.out_channels, spec.kernel_size, spec.in_channels};
    T2MX_ASSIGN_OR_RETURN(unpacked,
                          AlignedBuffer::allocate(static_cast<std::size_t>(spec.out_channels) *
                                                  spec.kernel_size * spec.in_channels));
    unpack_int8_weights(spec.weights, shape, static_cast<std::int8_t*>(unpacked.data()));
    weights = static_cast<const std::int8_t*>(unpacked.data());
  }
  xnn_operator_t op = nullptr;
  const uint32_t pad = static_cast<uint32_t>(spec.padding);
  const xnn_status status = xnn_create_convolution2d_nhwc_qc8(
      /*input_padding_top=*/0, /*right=*/pad, /*bottom=*/0, /*left=*/pad,
      /*kernel_height=*/1, static_cast<uint32_t>(spec.kernel_size),
      /*subsampling_height=*/1, static_cast<uint32_t>(spec.stride),
      /*dilation_height=*/1, static_cast<uint32_t>(spec.dilation), /*groups=*/1,
      static_cast<size_t>(spec.in_channels), static_cast<size_t>(spec.out_channels),
      /*input_channel_stride=*/static_cast<size_t>(spec.in_channels),
      /*output_channel_stride=*/static_cast<size_t>(spec.out_channels),
      static_cast<int8_t>(spec.input_zero_point), spec.input_scale, spec.weight_scales, weights,
      spec.bias_q, static_cast<int8_t>(spec.output_zero_point), spec.output_scale,
      /*output_min=*/-128, /*output_max=*/127, /*flags=*/0, &op);
  if (status != xnn_status_success) {
    return Status::error(
        StatusCode::kInvalidArgument,
        "xnn_create_convolution2d_nhwc_qc8 failed (status %d) for conv1d %d->%d k=%d",
        static_cast<int>(status), spec.in_channels, spec.out_channels, spec.kernel_size);
  }
  return XnnpackQc8Convolution(op);
}

XnnpackQc8Convolution::~XnnpackQc8Convolution() {
  release();
}

void XnnpackQc8Convolution::release() {
  if (op_ != nullptr) xnn_delete_operator(op_);
  op_ = nullptr;
}

Status XnnpackQc8Convolution::run(const std::int8_t* x, int batch, int width, std::int8_t* y,
                                  platform::ThreadPool* pool) const {
  pthreadpool_t threads = pool != nullptr ? pool->pthreadpool() : nullptr;
  xnn_status status = xnn_setup_convolution2d_nhwc_qc8(
      op_, static_cast<size_t>(batch), /*height=*/1, static_cast<size_t>(width), x, y, threads);
  if (status != xnn_status_success) {
    return Status::error(
        StatusCode::kInvalidArgument,
        "xnn_setup_convolution2d_nhwc_qc8 failed (status %d) for batch %d width %d",
        static_cast<int>(status), batch, width);
  }
  if (pool != nullptr) pool->note_external_dispatch();
  status = xnn_run_operator(op_, threads);
  if (status != xnn_status_success) {
    return Status::error(StatusCode::kInternal, "xnn_run_operator failed (status %d)",
                         static_cast<int>(status));
  }
  return Status::success();
}

}  // namespace t2mx::kernels::xnnpack
