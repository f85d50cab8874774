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

}  // namespace

Result<DecoderConv> DecoderConv::create(const fb::Conv1d& conv, int in, int out, int kernel,
                                        int dilation, int left, int right) {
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
  // Float: [out][in][k] (PyTorch) -> [k][out][in], so each tap is a contiguous linear layer.
  c.float_weights_.resize(static_cast<std::size_t>(kernel) * out * in);
  for (int o = 0; o < out; ++o) {
    for (int i = 0; i < in; ++i) {
      for (int j = 0; j < kernel; ++j) {
        const std::size_t src = (static_cast<std::size_t>(o) * in + i) * kernel + j;
        const float v = w.dtype == fb::DType::FP16 ? half_to_float(w.as<std::uint16_t>()[src])
                                                   : w.as<float>()[src];
        c.float_weights_[(static_cast<std::size_t>(j) * out + o) * in + i] = v;
      }
    }
  }
  return c;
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
