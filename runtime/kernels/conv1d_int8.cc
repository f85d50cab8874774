// Conv1dInt8 operator (see conv1d_int8.h).
#include "runtime/kernels/conv1d_int8.h"

#include "runtime/kernels/reference/linear_int8.h"

namespace t2mx::kernels {

Result<Conv1dInt8> Conv1dInt8::create(const Conv1dInt8Spec& spec, Int8Backend backend) {
  T2MX_RETURN_IF_ERROR(validate_conv1d_spec(spec));
  Conv1dInt8 op;
  op.spec_ = spec;
  op.backend_ = backend == Int8Backend::kAuto ? choose_conv1d_backend(spec) : backend;
  if (op.backend_ != Int8Backend::kReference) {
    auto core = Int8LayerCore::create(spec, /*dynamic_input=*/false, /*bias=*/nullptr, op.backend_);
    if (!core.ok()) {
      return core.status().with_context("conv1d %d->%d k=%d", spec.in_channels, spec.out_channels,
                                        spec.kernel_size);
    }
    op.core_.emplace(std::move(core).value());
  }
  return op;
}

Status Conv1dInt8::check(const std::int8_t* x, int in_time, const void* y,
                         OutputType output) const {
  if (output != spec_.output) {
    return Status::error(StatusCode::kFailedPrecondition, "conv1d run: output is %s, spec says %s",
                         output == OutputType::kInt8 ? "int8" : "fp32",
                         spec_.output == OutputType::kInt8 ? "int8" : "fp32");
  }
  if (x == nullptr) return Status::error(StatusCode::kInvalidArgument, "conv1d run: x is null");
  if (y == nullptr) return Status::error(StatusCode::kInvalidArgument, "conv1d run: y is null");
  if (output_length(in_time) <= 0) {
    return Status::error(
        StatusCode::kInvalidArgument,
        "conv1d run: in_time = %d gives no output (kernel %d, dilation %d, padding %d)", in_time,
        spec_.kernel_size, spec_.dilation, spec_.padding);
  }
  return Status::success();
}

Status Conv1dInt8::run(const std::int8_t* x, int in_time, float* y,
                       platform::ThreadPool* pool) const {
  T2MX_RETURN_IF_ERROR(check(x, in_time, y, OutputType::kFloat32));
  if (!core_.has_value()) {
    reference::conv1d_int8_f32(spec_, x, in_time, y);
    return Status::success();
  }
  return core_->run(x, in_time, output_length(in_time), nullptr, y, pool);
}

Status Conv1dInt8::run(const std::int8_t* x, int in_time, std::int8_t* y,
                       platform::ThreadPool* pool) const {
  T2MX_RETURN_IF_ERROR(check(x, in_time, y, OutputType::kInt8));
  if (!core_.has_value()) {
    reference::conv1d_int8_i8(spec_, x, in_time, y);
    return Status::success();
  }
  return core_->run(x, in_time, output_length(in_time), nullptr, y, pool);
}

}  // namespace t2mx::kernels
