// LinearInt8 operator (see linear_int8.h).
#include "runtime/kernels/linear_int8.h"

#include <algorithm>

#include "runtime/kernels/reference/linear_int8.h"

namespace t2mx::kernels {

Result<LinearInt8> LinearInt8::create(const LinearInt8Spec& spec, Int8Backend backend) {
  T2MX_RETURN_IF_ERROR(validate_linear_spec(spec));
  LinearInt8 op;
  op.spec_ = spec;
  op.backend_ = backend == Int8Backend::kAuto ? choose_linear_backend(spec) : backend;
  if (op.backend_ != Int8Backend::kReference) {
    const bool dynamic = spec.input == InputQuantization::kDynamicPerRow;
    if (op.backend_ == Int8Backend::kXnnpack && spec.output != OutputType::kInt8) {
      return Status::error(StatusCode::kInvalidArgument,
                           "linear backend xnnpack: needs static input and int8 output");
    }
    auto core = Int8LayerCore::create(conv1d_spec_of_linear(spec), dynamic, spec.bias, op.backend_);
    if (!core.ok())
      return core.status().with_context("linear %d->%d", spec.in_features, spec.out_features);
    op.core_.emplace(std::move(core).value());
  }
  return op;
}

Status LinearInt8::check(const std::int8_t* x, const float* row_scales, int rows, const void* y,
                         OutputType output) const {
  if (output != spec_.output) {
    return Status::error(StatusCode::kFailedPrecondition, "linear run: output is %s, spec says %s",
                         output == OutputType::kInt8 ? "int8" : "fp32",
                         spec_.output == OutputType::kInt8 ? "int8" : "fp32");
  }
  if (x == nullptr) return Status::error(StatusCode::kInvalidArgument, "linear run: x is null");
  if (y == nullptr) return Status::error(StatusCode::kInvalidArgument, "linear run: y is null");
  if (rows <= 0)
    return Status::error(StatusCode::kInvalidArgument, "linear run: rows = %d must be > 0", rows);
  const bool dynamic = spec_.input == InputQuantization::kDynamicPerRow;
  if (dynamic && row_scales == nullptr) {
    return Status::error(StatusCode::kInvalidArgument,
                         "linear run: row_scales is null (dynamic per-row input needs them)");
  }
  if (!dynamic && row_scales != nullptr) {
    return Status::error(StatusCode::kInvalidArgument,
                         "linear run: row_scales given for static per-tensor input");
  }
  return Status::success();
}

Status LinearInt8::run(const std::int8_t* x, const float* row_scales, int rows, float* y,
                       platform::ThreadPool* pool) const {
  T2MX_RETURN_IF_ERROR(check(x, row_scales, rows, y, OutputType::kFloat32));
  if (!core_.has_value()) {
    reference::linear_int8_f32(spec_, x, row_scales, rows, y);
    return Status::success();
  }
  return core_->run(x, rows, rows, row_scales, y, pool);
}

Status LinearInt8::run_blocks(const std::int8_t* x, const float* row_scales, int rows, float* y,
                              int block_begin, int block_end) const {
  T2MX_RETURN_IF_ERROR(check(x, row_scales, rows, y, OutputType::kFloat32));
  if (block_begin < 0 || block_end > blocks() || block_begin > block_end) {
    return Status::error(StatusCode::kOutOfRange, "linear run_blocks: [%d, %d) outside [0, %d)",
                         block_begin, block_end, blocks());
  }
  if (backend_ == Int8Backend::kXnnpack) {
    return Status::error(StatusCode::kFailedPrecondition,
                         "linear run_blocks: the xnnpack backend runs whole layers only");
  }
  if (!core_.has_value()) {
    const int o0 = 16 * block_begin;
    const int o1 = std::min(16 * block_end, spec_.out_features);
    reference::linear_int8_f32_outputs(spec_, x, row_scales, rows, o0, o1, y);
    return Status::success();
  }
  core_->run_blocks(x, rows, row_scales, y, block_begin, block_end);
  return Status::success();
}

Status LinearInt8::run(const std::int8_t* x, int rows, std::int8_t* y,
                       platform::ThreadPool* pool) const {
  T2MX_RETURN_IF_ERROR(check(x, nullptr, rows, y, OutputType::kInt8));
  if (!core_.has_value()) {
    reference::linear_int8_i8(spec_, x, rows, y);
    return Status::success();
  }
  return core_->run(x, rows, rows, nullptr, y, pool);
}

}  // namespace t2mx::kernels
