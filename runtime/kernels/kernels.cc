// Argument checks and dispatch of the fp32 / helper kernels (see kernels.h). quantize_rows,
// GELU (erf), softmax, layer norm and the attention step have SIMD versions; the others run the
// reference loops (a small part of a step next to the int8 layers).
#include "runtime/kernels/kernels.h"

#include "runtime/kernels/dispatch.h"
#include "runtime/kernels/float_kernels.h"
#include "runtime/kernels/reference/attention_step.h"
#include "runtime/kernels/reference/layer_norm.h"
#include "runtime/kernels/reference/lookup.h"
#include "runtime/kernels/reference/softmax.h"
#include "runtime/kernels/reference/upsample.h"

namespace t2mx::kernels {
namespace {

Status check_buffers(const char* kernel, const void* in, const void* out) {
  if (in == nullptr)
    return Status::error(StatusCode::kInvalidArgument, "%s: input is null", kernel);
  if (out == nullptr)
    return Status::error(StatusCode::kInvalidArgument, "%s: output is null", kernel);
  return Status::success();
}

Status check_positive(const char* kernel, const char* name, int value) {
  if (value <= 0) {
    return Status::error(StatusCode::kInvalidArgument, "%s: %s = %d must be > 0", kernel, name,
                         value);
  }
  return Status::success();
}

Status check_ids(const std::int32_t* ids, int count, int entries) {
  if (ids == nullptr)
    return Status::error(StatusCode::kInvalidArgument, "embedding_lookup: ids is null");
  for (int i = 0; i < count; ++i) {
    if (ids[i] < 0 || ids[i] >= entries) {
      return Status::error(StatusCode::kOutOfRange,
                           "embedding_lookup: ids[%d] = %d outside [0, %d)", i, ids[i], entries);
    }
  }
  return Status::success();
}

}  // namespace

Status quantize_rows(const float* x, int rows, int cols, std::int8_t* q, float* scales) {
  T2MX_RETURN_IF_ERROR(check_buffers("quantize_rows", x, q));
  if (scales == nullptr)
    return Status::error(StatusCode::kInvalidArgument, "quantize_rows: scales is null");
  T2MX_RETURN_IF_ERROR(check_positive("quantize_rows", "rows", rows));
  T2MX_RETURN_IF_ERROR(check_positive("quantize_rows", "cols", cols));
  quantize_rows_kernel()(x, rows, cols, q, scales);
  return Status::success();
}

Status layer_norm(const float* x, int rows, int cols, const float* gamma, const float* beta,
                  float eps, float* y) {
  T2MX_RETURN_IF_ERROR(check_buffers("layer_norm", x, y));
  if (gamma == nullptr || beta == nullptr) {
    return Status::error(StatusCode::kInvalidArgument, "layer_norm: gamma or beta is null");
  }
  T2MX_RETURN_IF_ERROR(check_positive("layer_norm", "rows", rows));
  T2MX_RETURN_IF_ERROR(check_positive("layer_norm", "cols", cols));
  if (!(eps > 0.0f))
    return Status::error(StatusCode::kInvalidArgument, "layer_norm: eps = %g must be > 0", eps);
  float_kernels().layer_norm(x, rows, cols, gamma, beta, eps, y);
  return Status::success();
}

Status gelu(const float* x, int count, GeluApproximation approximation, float* y) {
  T2MX_RETURN_IF_ERROR(check_buffers("gelu", x, y));
  T2MX_RETURN_IF_ERROR(check_positive("gelu", "count", count));
  if (approximation == GeluApproximation::kErf) {
    float_kernels().gelu_erf(x, count, y);
  } else {
    reference::gelu(x, count, approximation, y);
  }
  return Status::success();
}

Status relu(const float* x, int count, float* y) {
  T2MX_RETURN_IF_ERROR(check_buffers("relu", x, y));
  T2MX_RETURN_IF_ERROR(check_positive("relu", "count", count));
  reference::relu_f32(x, count, y);
  return Status::success();
}

Status relu(const std::int8_t* x, int count, std::int32_t zero_point, std::int8_t* y) {
  T2MX_RETURN_IF_ERROR(check_buffers("relu", x, y));
  T2MX_RETURN_IF_ERROR(check_positive("relu", "count", count));
  if (zero_point < -128 || zero_point > 127) {
    return Status::error(StatusCode::kInvalidArgument, "relu: zero_point = %d outside [-128, 127]",
                         zero_point);
  }
  reference::relu_int8(x, count, zero_point, y);
  return Status::success();
}

Status softmax(const float* x, int rows, int cols, float* y) {
  T2MX_RETURN_IF_ERROR(check_buffers("softmax", x, y));
  T2MX_RETURN_IF_ERROR(check_positive("softmax", "rows", rows));
  T2MX_RETURN_IF_ERROR(check_positive("softmax", "cols", cols));
  float_kernels().softmax(x, rows, cols, y);
  return Status::success();
}

Status attention_step(const AttentionStepShape& shape, const float* q, const float* k_cache,
                      const float* v_cache, float* scores, float* out) {
  T2MX_RETURN_IF_ERROR(check_buffers("attention_step", q, out));
  if (k_cache == nullptr || v_cache == nullptr || scores == nullptr) {
    return Status::error(StatusCode::kInvalidArgument,
                         "attention_step: k_cache, v_cache or scores is null");
  }
  T2MX_RETURN_IF_ERROR(check_positive("attention_step", "heads", shape.heads));
  T2MX_RETURN_IF_ERROR(check_positive("attention_step", "head_dim", shape.head_dim));
  T2MX_RETURN_IF_ERROR(check_positive("attention_step", "max_len", shape.max_len));
  if (shape.length < 1 || shape.length > shape.max_len) {
    return Status::error(StatusCode::kOutOfRange,
                         "attention_step: length = %d outside [1, max_len = %d]", shape.length,
                         shape.max_len);
  }
  float_kernels().attention_step(shape, q, k_cache, v_cache, scores, out);
  return Status::success();
}

Status embedding_lookup(const float* table, int entries, int dim, const std::int32_t* ids,
                        int count, float* out) {
  T2MX_RETURN_IF_ERROR(check_buffers("embedding_lookup", table, out));
  T2MX_RETURN_IF_ERROR(check_positive("embedding_lookup", "entries", entries));
  T2MX_RETURN_IF_ERROR(check_positive("embedding_lookup", "dim", dim));
  T2MX_RETURN_IF_ERROR(check_positive("embedding_lookup", "count", count));
  T2MX_RETURN_IF_ERROR(check_ids(ids, count, entries));
  reference::embedding_lookup_f32(table, dim, ids, count, out);
  return Status::success();
}

Status embedding_lookup(const std::int8_t* table, const float* row_scales, int entries, int dim,
                        const std::int32_t* ids, int count, float* out) {
  T2MX_RETURN_IF_ERROR(check_buffers("embedding_lookup", table, out));
  if (row_scales == nullptr) {
    return Status::error(StatusCode::kInvalidArgument, "embedding_lookup: row_scales is null");
  }
  T2MX_RETURN_IF_ERROR(check_positive("embedding_lookup", "entries", entries));
  T2MX_RETURN_IF_ERROR(check_positive("embedding_lookup", "dim", dim));
  T2MX_RETURN_IF_ERROR(check_positive("embedding_lookup", "count", count));
  T2MX_RETURN_IF_ERROR(check_ids(ids, count, entries));
  reference::embedding_lookup_int8(table, row_scales, dim, ids, count, out);
  return Status::success();
}

Status upsample_nearest2x(const float* x, int time, int channels, float* y) {
  T2MX_RETURN_IF_ERROR(check_buffers("upsample_nearest2x", x, y));
  T2MX_RETURN_IF_ERROR(check_positive("upsample_nearest2x", "time", time));
  T2MX_RETURN_IF_ERROR(check_positive("upsample_nearest2x", "channels", channels));
  reference::upsample_nearest2x_f32(x, time, channels, y);
  return Status::success();
}

Status upsample_nearest2x(const std::int8_t* x, int time, int channels, std::int8_t* y) {
  T2MX_RETURN_IF_ERROR(check_buffers("upsample_nearest2x", x, y));
  T2MX_RETURN_IF_ERROR(check_positive("upsample_nearest2x", "time", time));
  T2MX_RETURN_IF_ERROR(check_positive("upsample_nearest2x", "channels", channels));
  reference::upsample_nearest2x_int8(x, time, channels, y);
  return Status::success();
}

}  // namespace t2mx::kernels
