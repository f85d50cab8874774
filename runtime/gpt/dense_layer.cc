// A model-file Linear as a runnable layer (see dense_layer.h).
#include "runtime/gpt/dense_layer.h"

#include <cmath>

#include "runtime/kernels/dispatch.h"
#include "runtime/kernels/float_kernels.h"
#include "runtime/kernels/reference/quantize_rows.h"
#include "runtime/model/tensor_view.h"

namespace t2mx::gpt {
namespace {

// The fastest own kernel, else the reference loops (never XNNPACK, see dense_layer.h).
kernels::Int8Backend own_backend() {
  for (kernels::Int8Backend b : {kernels::Int8Backend::kAvx512Vnni, kernels::Int8Backend::kAvx2,
                                 kernels::Int8Backend::kNeonDotprod, kernels::Int8Backend::kNeon}) {
    if (kernels::int8_gemm_kernel(b) != nullptr) return b;
  }
  return kernels::Int8Backend::kReference;
}

}  // namespace

Result<DenseLayer> DenseLayer::create(const fb::Linear& layer, int in, int out) {
  DenseLayer d;
  d.in_ = in;
  d.out_ = out;
  const model::TensorView w = model::view_of(layer.weight());
  const model::TensorView b = model::view_of(layer.bias());
  d.dtype_ = w.dtype;
  if (w.dtype != fb::DType::INT8) {
    d.weights_ = w.data;
    d.bias_ = b.data != nullptr ? b.as<float>() : nullptr;
    return d;
  }
  const fb::ActivationQuant* oq = layer.output_quant();
  if (oq != nullptr && oq->kind() != fb::ActivationQuantKind::FLOAT) {
    return Status::error(StatusCode::kFailedPrecondition,
                         "int8 output quantization: the GPT runs its layers with fp32 outputs");
  }
  kernels::LinearInt8Spec spec;
  spec.in_features = in;
  spec.out_features = out;
  spec.weights = w.as<std::int8_t>();
  spec.weights_packed = w.layout == fb::TensorLayout::INT8_GEMM_16X4;
  spec.weight_scales = w.scales;
  const fb::ActivationQuant* iq = layer.input_quant();
  if (iq->kind() == fb::ActivationQuantKind::STATIC_PER_TENSOR) {
    d.static_input_ = true;
    d.input_scale_ = iq->scale();
    d.input_zero_point_ = iq->zero_point();
    spec.input = kernels::InputQuantization::kStaticPerTensor;
    spec.input_scale = iq->scale();
    spec.input_zero_point = iq->zero_point();
    spec.bias_q = b.data != nullptr ? b.as<std::int32_t>() : nullptr;
  } else {
    spec.input = kernels::InputQuantization::kDynamicPerRow;
    spec.bias = b.data != nullptr ? b.as<float>() : nullptr;
  }
  T2MX_ASSIGN_OR_RETURN(kernels::LinearInt8 op, kernels::LinearInt8::create(spec, own_backend()));
  d.linear_.emplace(std::move(op));
  return d;
}

std::size_t DenseLayer::quantized_bytes(int rows, int in) {
  return static_cast<std::size_t>(rows) * in + kernels::kInt8InputPaddingBytes;
}

void DenseLayer::quantize_input(const float* x, int rows, QuantizedRows to) const {
  if (!static_input_) {
    kernels::quantize_rows_kernel()(x, rows, in_, to.q, to.scales);
    return;
  }
  // Static: the same IEEE operations everywhere.
  kernels::reference::quantize_static(x, static_cast<std::size_t>(rows) * in_, input_scale_,
                                      input_zero_point_, to.q);
}

void DenseLayer::run_quantized(QuantizedRows x, int rows, float* y,
                               platform::ThreadPool* pool) const {
  // Shapes were fixed at load; the operator's own checks cannot fail here.
  (void)linear_->run(x.q, static_input_ ? nullptr : x.scales, rows, y, pool);
}

void DenseLayer::run(const float* x, int rows, QuantizedRows scratch, float* y,
                     platform::ThreadPool* pool) const {
  if (linear_.has_value()) {
    quantize_input(x, rows, scratch);
    run_quantized(scratch, rows, y, pool);
    return;
  }
  const kernels::FloatKernels& k = kernels::float_kernels();
  // Output channels in blocks of 16 per task: each output is one thread's dot product.
  const auto part = [&](std::size_t begin, std::size_t end) {
    const int o0 = static_cast<int>(begin), o1 = static_cast<int>(end);
    if (dtype_ == fb::DType::FP16) {
      k.linear_f16(x, rows, in_, static_cast<const std::uint16_t*>(weights_), bias_, out_, o0, o1,
                   y);
    } else {
      k.linear_f32(x, rows, in_, static_cast<const float*>(weights_), bias_, out_, o0, o1, y);
    }
  };
  if (pool == nullptr) {
    part(0, static_cast<std::size_t>(out_));
  } else {
    pool->parallel_for_per_thread(static_cast<std::size_t>(out_), 16, part);
  }
}

void DenseLayer::run_blocks(const float* x, QuantizedRows q, int rows, float* y, int b0,
                            int b1) const {
  if (linear_.has_value()) {
    (void)linear_->run_blocks(q.q, static_input_ ? nullptr : q.scales, rows, y, b0, b1);
    return;
  }
  const kernels::FloatKernels& k = kernels::float_kernels();
  const int o0 = 16 * b0, o1 = 16 * b1 < out_ ? 16 * b1 : out_;
  if (dtype_ == fb::DType::FP16) {
    k.linear_f16(x, rows, in_, static_cast<const std::uint16_t*>(weights_), bias_, out_, o0, o1, y);
  } else {
    k.linear_f32(x, rows, in_, static_cast<const float*>(weights_), bias_, out_, o0, o1, y);
  }
}

void run_products(const Product* products, int count, int rows, platform::ThreadPool* pool) {
  std::size_t total = 0;
  for (int i = 0; i < count; ++i) total += static_cast<std::size_t>(products[i].layer->blocks());
  // Global block g belongs to the product whose range holds it; a thread's range may span
  // several products.
  const auto part = [&](std::size_t begin, std::size_t end) {
    std::size_t first = 0;
    for (int i = 0; i < count && begin < end; ++i) {
      const Product& p = products[i];
      const std::size_t blocks = static_cast<std::size_t>(p.layer->blocks());
      const std::size_t last = first + blocks;
      if (begin < last) {
        const std::size_t b1 = end < last ? end : last;
        p.layer->run_blocks(p.x, p.q, rows, p.y, static_cast<int>(begin - first),
                            static_cast<int>(b1 - first));
        begin = b1;
      }
      first = last;
    }
  };
  if (pool == nullptr || pool->num_threads() <= 1) {
    part(0, total);
  } else {
    pool->parallel_for_per_thread(total, 1, part);
  }
}

}  // namespace t2mx::gpt
