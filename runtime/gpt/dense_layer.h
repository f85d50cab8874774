// DenseLayer: one Linear of the model file, ready to run: int8 weights used in place from the
// mapped file through t2mx's own kernels (never XNNPACK: its operators copy weights, are not
// safe to share between threads and round differently across CPUs), or fp32 / fp16 weights
// through the float kernels. Made once per model at load (creating an int8 operator allocates
// its small per-channel tables), then shared read-only by every session and thread.
//
// Inputs are fp32 rows. An int8 layer needs them quantized; layers reading the same input (an
// attention block's query, key and value) share one quantization: quantize_input() once, then
// run_quantized() on each. run() does both for a single layer. No call allocates.
#pragma once

#include <cstdint>
#include <optional>

#include "platform/thread_pool.h"
#include "runtime/core/result.h"
#include "runtime/kernels/linear_int8.h"
#include "schemas/t2mx_model_generated.h"

namespace t2mx::gpt {

// Quantized rows of an fp32 input: q [rows][in] (+ kInt8InputPaddingBytes readable), one
// scale per row (dynamic per-row input) or the layer's static scale.
struct QuantizedRows {
  std::int8_t* q = nullptr;
  float* scales = nullptr;  // [rows]
};

class DenseLayer {
 public:
  DenseLayer() = default;  // an empty layer, to be assigned from create()
  // `layer` must come from a verified model (shapes [out, in] checked there). Errors:
  // kFailedPrecondition for a layer this runtime does not run (int8 output quantization).
  static Result<DenseLayer> create(const fb::Linear& layer, int in, int out);

  int in() const { return in_; }
  int out() const { return out_; }
  bool int8() const { return linear_.has_value(); }
  bool static_input() const { return static_input_; }

  // Bytes of scratch quantize_input() needs for `rows` rows (0 for float layers).
  static std::size_t quantized_bytes(int rows, int in);

  // x [rows][in] -> `to` (int8 layers only; the input quantization of this layer).
  void quantize_input(const float* x, int rows, QuantizedRows to) const;
  // y [rows][out] = x W^T + b from quantize_input's result (int8 layers).
  void run_quantized(QuantizedRows x, int rows, float* y, platform::ThreadPool* pool) const;
  // Any layer: y [rows][out] from fp32 x [rows][in]; `scratch` as for quantize_input (unused
  // by float layers).
  void run(const float* x, int rows, QuantizedRows scratch, float* y,
           platform::ThreadPool* pool) const;

  // Output blocks of 16 channels, and blocks [b0, b1) of every row on the calling thread (the
  // unit run_products() spreads over threads). `x`: fp32 rows (float layers); `q`: this
  // layer's quantized input (int8 layers).
  int blocks() const { return (out_ + 15) / 16; }
  void run_blocks(const float* x, QuantizedRows q, int rows, float* y, int b0, int b1) const;

 private:
  int in_ = 0, out_ = 0;
  std::optional<kernels::LinearInt8> linear_;
  bool static_input_ = false;
  float input_scale_ = 0.0f;
  std::int32_t input_zero_point_ = 0;
  fb::DType dtype_ = fb::DType::FP32;  // float layers: FP32 or FP16
  const void* weights_ = nullptr;      // float layers: [out][in]
  const float* bias_ = nullptr;        // fp32 bias or null
};

// One product of a batch: `layer` on rows `x` (fp32; float layers) or `q` (quantized with the
// layer's quantize_input; int8 layers), into `y` [rows][layer->out()].
struct Product {
  const DenseLayer* layer = nullptr;
  const float* x = nullptr;
  QuantizedRows q;
  float* y = nullptr;
};

// Runs independent products as ONE thread-pool dispatch: all their output blocks, split into
// one contiguous range per thread (so each thread streams its weights in order). At one row
// per token a dispatch costs about as much as a small product, so a GPT step batches what it
// can (a block's query, key and value; the branches' layers). Results are those of running
// each product alone. `pool` null: the calling thread.
void run_products(const Product* products, int count, int rows, platform::ThreadPool* pool);

}  // namespace t2mx::gpt
