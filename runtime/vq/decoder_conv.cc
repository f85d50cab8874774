// One decoder convolution, tap by tap (see decoder_conv.h).
#include "runtime/vq/decoder_conv.h"

#include <cstring>

#include "runtime/core/half.h"
#include "runtime/kernels/dispatch.h"
#include "runtime/kernels/float_kernels.h"
#include "runtime/kernels/int8_weight_packing.h"
#include "runtime/kernels/reference/linear_int8.h"
#include "runtime/kernels/reference/quantize_rows.h"
#include "runtime/model/tensor_view.h"

namespace t2mx::vq {
namespace {

kernels::Int8Backend own_backend() {
  for (kernels::Int8Backend b : {kernels::Int8Backend::kAvx512Vnni, kernels::Int8Backend::kAvx2,
                                 kernels::Int8Backend::kNeonDotprod, kernels::Int8Backend::kNeon}) {
    if (kernels::int8_gemm_kernel(b) != nullptr) return b;
  }
  return kernels::Int8Backend::kReference;
}

// The conv's real-valued weight[o][i][j] (int8 files: the dequantized value).
float real_weight(const model::TensorView& w, const kernels::FileWeightLayout& layout, int o, int i,
                  int j) {
  if (w.dtype == fb::DType::INT8) {
    return static_cast<float>(w.as<std::int8_t>()[layout.offset(o, i, j)]) * w.scales[o];
  }
  const std::size_t src =
      (static_cast<std::size_t>(o) * layout.in_channels + i) * layout.taps + j;  // [out][in][k]
  return w.dtype == fb::DType::FP16 ? half_to_float(w.as<std::uint16_t>()[src])
                                    : w.as<float>()[src];
}

}  // namespace

const char* decoder_backend_name(DecoderBackend backend) {
  return backend == DecoderBackend::kXnnpack ? "xnnpack" : "t2mx";
}

std::size_t DecoderConv::prepared_bytes() const {
  return sizeof(float) * (float_weights_.size() + xnnpack_weights_.size() + static_bias_.size());
}

Result<DecoderConv> DecoderConv::create(const fb::Conv1d& conv, int in, int out, int kernel,
                                        int dilation, int left, int right, DecoderBackend backend) {
  DecoderConv c;
  c.in_ = in;
  c.out_ = out;
  c.kernel_ = kernel;
  c.dilation_ = dilation;
  c.left_ = left;
  c.right_ = right;
  const model::TensorView w = model::view_of(conv.weight());
  const model::TensorView b = model::view_of(conv.bias());
  c.bias_ = b.data != nullptr ? b.as<float>() : nullptr;
  if (w.dtype == fb::DType::INT8) {
    const fb::ActivationQuant* iq = conv.input_quant();
    const fb::ActivationQuant* oq = conv.output_quant();
    if (iq == nullptr || iq->kind() == fb::ActivationQuantKind::FLOAT ||
        (oq != nullptr && oq->kind() != fb::ActivationQuantKind::FLOAT)) {
      return Status::error(StatusCode::kFailedPrecondition,
                           "int8 decoder convs run with dynamic per-frame or static int8 input "
                           "and fp32 output");
    }
    if (iq->kind() == fb::ActivationQuantKind::STATIC_PER_TENSOR) {
      c.static_input_ = true;
      c.input_scale_ = iq->scale();
      c.input_zero_point_ = iq->zero_point();
      c.bias_ = nullptr;
      if (b.data != nullptr) {  // INT32 (the verifier's rule for a static input)
        c.static_bias_.resize(static_cast<std::size_t>(out));
        for (int o = 0; o < out; ++o) {
          c.static_bias_[static_cast<std::size_t>(o)] = static_cast<float>(
              double(b.as<std::int32_t>()[o]) * double(c.input_scale_) * double(w.scales[o]));
        }
        c.bias_ = c.static_bias_.data();
      }
    }
    const kernels::FileWeightLayout layout{out, in, kernel};
    if (backend == DecoderBackend::kXnnpack) return std::move(c).with_xnnpack_weights(w);
    for (int j = 0; j < kernel; ++j) {
      kernels::LinearInt8Spec spec;
      spec.in_features = in;
      spec.out_features = out;
      spec.weights = w.as<std::int8_t>() + static_cast<std::size_t>(j) * layout.tap_bytes();
      spec.weights_packed = true;
      spec.weight_scales = w.scales;
      spec.input = c.static_input_ ? kernels::InputQuantization::kStaticPerTensor
                                   : kernels::InputQuantization::kDynamicPerRow;
      spec.input_scale = c.input_scale_;
      spec.input_zero_point = c.input_zero_point_;
      T2MX_ASSIGN_OR_RETURN(kernels::LinearInt8 tap,
                            kernels::LinearInt8::create(spec, own_backend()));
      c.taps_.push_back(std::move(tap));
    }
    return c;
  }
  if (backend == DecoderBackend::kXnnpack) return std::move(c).with_xnnpack_weights(w);
  // Float: [out][in][k] (PyTorch) -> [k][out][in], so each tap is a contiguous linear layer.
  const kernels::FileWeightLayout layout{out, in, kernel};
  c.float_weights_.resize(static_cast<std::size_t>(kernel) * out * in);
  for (int o = 0; o < out; ++o) {
    for (int i = 0; i < in; ++i) {
      for (int j = 0; j < kernel; ++j) {
        c.float_weights_[(static_cast<std::size_t>(j) * out + o) * in + i] =
            real_weight(w, layout, o, i, j);
      }
    }
  }
  return c;
}

DecoderConv DecoderConv::with_xnnpack_weights(const model::TensorView& w) && {
  const kernels::FileWeightLayout layout{out_, in_, kernel_};
  xnnpack_weights_.resize(static_cast<std::size_t>(kernel_) * out_ * in_);
  for (int o = 0; o < out_; ++o) {
    for (int j = 0; j < kernel_; ++j) {
      for (int i = 0; i < in_; ++i) {
        xnnpack_weights_[(static_cast<std::size_t>(o) * kernel_ + j) * in_ + i] =
            real_weight(w, layout, o, i, j);
      }
    }
  }
  // The input is fp32 rows now, whatever the file quantized it as.
  static_input_ = false;
  return std::move(*this);
}

void DecoderConv::quantize(const float* x, int frames, std::int8_t* q, float* scales,
                           bool reference) const {
  if (!int8()) return;
  if (static_input_) {
    kernels::reference::quantize_static(x, static_cast<std::size_t>(frames) * in_, input_scale_,
                                        input_zero_point_, q);
    for (int r = 0; r < frames; ++r) scales[r] = input_scale_;
    return;
  }
  (reference ? &kernels::reference::quantize_rows : kernels::quantize_rows_kernel())(x, frames, in_,
                                                                                     q, scales);
}

void DecoderConv::pad(int frames, std::int8_t* q, float* scales) const {
  if (!int8()) return;
  std::memset(q, static_input_ ? input_zero_point_ : 0, static_cast<std::size_t>(frames) * in_);
  for (int r = 0; r < frames; ++r) scales[r] = static_input_ ? input_scale_ : 0.0f;
}

void DecoderConv::run(const std::int8_t* q, const float* scales, const float* xf, int rows,
                      float* y, float* tap_scratch, bool reference) const {
  const std::size_t n = static_cast<std::size_t>(rows) * out_;
  if (xnnpack()) {
    // The specification of XNNPACK's conv: bias, then every tap and input in order.
    for (int r = 0; r < rows; ++r) {
      for (int o = 0; o < out_; ++o) {
        float acc = bias_ != nullptr ? bias_[o] : 0.0f;
        const float* w = xnnpack_weights_.data() + static_cast<std::size_t>(o) * kernel_ * in_;
        for (int j = 0; j < kernel_; ++j) {
          const float* x = xf + static_cast<std::size_t>(r + j * dilation_) * in_;
          for (int i = 0; i < in_; ++i) acc += x[i] * w[static_cast<std::size_t>(j) * in_ + i];
        }
        y[static_cast<std::size_t>(r) * out_ + o] = acc;
      }
    }
    return;
  }
  const kernels::FloatKernels& k =
      reference ? kernels::reference_float_kernels() : kernels::float_kernels();
  for (int j = 0; j < kernel_; ++j) {
    float* dst = j == 0 ? y : tap_scratch;
    const std::size_t first = static_cast<std::size_t>(j) * dilation_;
    // A static input's scale is in the operator; row scales are for dynamic input only.
    const float* row_scales = static_input_ || scales == nullptr ? nullptr : scales + first;
    if (int8() && reference) {
      kernels::reference::linear_int8_f32(taps_[static_cast<std::size_t>(j)].spec(),
                                          q + first * in_, row_scales, rows, dst);
    } else if (int8()) {
      (void)taps_[static_cast<std::size_t>(j)].run(q + first * in_, row_scales, rows, dst, nullptr);
    } else {
      k.linear_f32(xf + first * in_, rows, in_,
                   float_weights_.data() + static_cast<std::size_t>(j) * out_ * in_, nullptr, out_,
                   0, out_, dst);
    }
    if (j > 0) {
      for (std::size_t i = 0; i < n; ++i) y[i] += tap_scratch[i];
    }
  }
  if (bias_ != nullptr) {
    for (int r = 0; r < rows; ++r) {
      float* row = y + static_cast<std::size_t>(r) * out_;
      for (int o = 0; o < out_; ++o) row[o] += bias_[o];
    }
  }
}

}  // namespace t2mx::vq
