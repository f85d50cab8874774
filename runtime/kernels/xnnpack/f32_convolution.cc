// XNNPACK f32 convolution as a conv1d (see f32_convolution.h).
#include "runtime/kernels/xnnpack/f32_convolution.h"

#include <xnnpack.h>

#include <limits>

#include "runtime/kernels/xnnpack/xnnpack_memory.h"

namespace t2mx::kernels::xnnpack {

Result<XnnpackF32Convolution> XnnpackF32Convolution::create(const F32Conv1dSpec& spec) {
  if (spec.in_channels <= 0 || spec.out_channels <= 0 || spec.kernel_size <= 0 ||
      spec.dilation <= 0 || spec.weights == nullptr) {
    return Status::error(StatusCode::kInvalidArgument,
                         "xnnpack f32 conv1d: in %d, out %d, kernel %d, dilation %d, weights %s",
                         spec.in_channels, spec.out_channels, spec.kernel_size, spec.dilation,
                         spec.weights == nullptr ? "null" : "set");
  }
  T2MX_RETURN_IF_ERROR(initialize_xnnpack());
  xnn_operator_t op = nullptr;
  const float inf = std::numeric_limits<float>::infinity();
  const xnn_status status = xnn_create_convolution2d_nhwc_f32(
      /*input_padding_top=*/0, /*right=*/0, /*bottom=*/0, /*left=*/0,
      /*kernel_height=*/1, static_cast<uint32_t>(spec.kernel_size),
      /*subsampling_height=*/1, /*subsampling_width=*/1,
      /*dilation_height=*/1, static_cast<uint32_t>(spec.dilation), /*groups=*/1,
      static_cast<size_t>(spec.in_channels), static_cast<size_t>(spec.out_channels),
      /*input_channel_stride=*/static_cast<size_t>(spec.in_channels),
      /*output_channel_stride=*/static_cast<size_t>(spec.out_channels), spec.weights, spec.bias,
      /*output_min=*/-inf, /*output_max=*/inf, /*flags=*/0, &op);
  if (status != xnn_status_success) {
    return Status::error(status == xnn_status_out_of_memory ? StatusCode::kArenaExhausted
                                                            : StatusCode::kInvalidArgument,
                         "xnn_create_convolution2d_nhwc_f32 failed (status %d) for conv1d %d->%d "
                         "k=%d dilation %d",
                         static_cast<int>(status), spec.in_channels, spec.out_channels,
                         spec.kernel_size, spec.dilation);
  }
  return XnnpackF32Convolution(op, spec);
}

XnnpackF32Convolution::XnnpackF32Convolution(XnnpackF32Convolution&& other) noexcept
    : op_(other.op_), spec_(other.spec_), set_up_(other.set_up_) {
  other.op_ = nullptr;
}

XnnpackF32Convolution& XnnpackF32Convolution::operator=(XnnpackF32Convolution&& other) noexcept {
  if (this != &other) {
    release();
    op_ = other.op_;
    spec_ = other.spec_;
    set_up_ = other.set_up_;
    other.op_ = nullptr;
  }
  return *this;
}

XnnpackF32Convolution::~XnnpackF32Convolution() {
  release();
}

void XnnpackF32Convolution::release() {
  if (op_ != nullptr) xnn_delete_operator(op_);
  op_ = nullptr;
}

Status XnnpackF32Convolution::setup(const float* x, int width, float* y,
                                    platform::ThreadPool* pool) {
  if (x == nullptr || y == nullptr || width < spec_.span()) {
    return Status::error(StatusCode::kInvalidArgument,
                         "xnnpack f32 conv1d setup: width %d (at least %d) or null buffers", width,
                         spec_.span());
  }
  const xnn_status status = xnn_setup_convolution2d_nhwc_f32(
      op_, /*batch_size=*/1, /*input_height=*/1, static_cast<size_t>(width), x, y,
      pool != nullptr ? pool->pthreadpool() : nullptr);
  if (status != xnn_status_success) {
    return Status::error(status == xnn_status_out_of_memory ? StatusCode::kArenaExhausted
                                                            : StatusCode::kInvalidArgument,
                         "xnn_setup_convolution2d_nhwc_f32 failed (status %d) for width %d",
                         static_cast<int>(status), width);
  }
  set_up_ = true;
  return Status::success();
}

Status XnnpackF32Convolution::run(platform::ThreadPool* pool) const {
  if (!set_up_) {
    return Status::error(StatusCode::kFailedPrecondition, "xnnpack f32 conv1d: run before setup");
  }
  pthreadpool_t threads = pool != nullptr ? pool->pthreadpool() : nullptr;
  if (pool != nullptr) pool->note_external_dispatch();
  const xnn_status status = xnn_run_operator(op_, threads);
  if (status != xnn_status_success) {
    return Status::error(StatusCode::kInternal, "xnn_run_operator failed (status %d)",
                         static_cast<int>(status));
  }
  return Status::success();
}

}  // namespace t2mx::kernels::xnnpack
