// DecoderConv: one Conv1d of a VQ decoder from the model file, as the decoders run it. The
// input is quantized one frame at a time (dynamic per-row: every frame its own scale; or one
// calibrated static scale and zero point for every frame), so a frame's contribution cannot
// stay in int32 across taps: each tap j runs as a linear product on
// the frames it reads (int8 weights in place from the file, FileWeightLayout: tap after tap),
// and the taps are summed in float in tap order:
//   y[t] = ((y_0 + y_1) + ... + y_{k-1}) + bias,  y_j = x[t - left + j * dilation] W_j^T,
// padding frames being exact zeros (static: rows of the zero point). A static conv's int32 bias
// (real bias[o] * input_scale * weight_scale[o]) is added in float after the taps, like the
// dynamic conv's fp32 bias. fp32 / fp16 convs (kept float) follow the same order with
// the float kernels (their weights are repacked once per model into [tap][out][in]). A
// decoder's convolutions all have stride 1.
//
// Made once per model (allocates: per-tap operators, float repacks), then read-only: shared by
// every session and thread. run() computes on the calling thread only and never allocates.
//
// DecoderBackend::kXnnpack (opt-in) runs the conv on XNNPACK's f32 convolution instead: Debian's
// XNNPACK (2022) has no int8 convolution with per-frame input scales or fp32 output, so the
// conv keeps fp32 weights ([out][tap][in], an int8 file's dequantized: 4x its bytes, once per
// model) and fp32 activations, and every session makes its own operators from them (XNNPACK
// packs one more copy per operator and binds it to the session's buffers, in the session's
// arena: streaming_decoder.h). Its results are the float conv of the dequantized weights, not
// the int8 path's: run() with `reference` is that conv in plain loops (the specification).
#pragma once

#include <cstdint>
#include <vector>

#include "runtime/core/result.h"
#include "runtime/kernels/linear_int8.h"
#include "schemas/t2mx_model_generated.h"

namespace t2mx::model {
struct TensorView;
}

namespace t2mx::vq {

// Who runs a decoder's convolutions: t2mx's own kernels (the default; weights in place) or
// XNNPACK's f32 convolution (per-session operators; see above).
enum class DecoderBackend { kT2mx, kXnnpack };
const char* decoder_backend_name(DecoderBackend backend);  // "t2mx", "xnnpack"

class DecoderConv {
 public:
  DecoderConv() = default;
  // `conv` from a verified model. left / right: the zero frames before / after the sequence
  // (symmetric: padding each; causal: look-ahead min(lookahead_frames, padding) on the right,
  // the rest on the left).
  static Result<DecoderConv> create(const fb::Conv1d& conv, int in, int out, int kernel,
                                    int dilation, int left, int right,
                                    DecoderBackend backend = DecoderBackend::kT2mx);

  int in() const { return in_; }
  int out() const { return out_; }
  int kernel() const { return kernel_; }
  int dilation() const { return dilation_; }
  int left() const { return left_; }
  int right() const { return right_; }
  // Frames of input one output reads: (kernel - 1) * dilation + 1 = left + right + 1.
  int span() const { return (kernel_ - 1) * dilation_ + 1; }
  bool int8() const { return !taps_.empty(); }
  // An XNNPACK conv: fp32 input rows; weights() [out][kernel][in] and bias() (fp32 [out] or
  // null) are what its operators are made of.
  bool xnnpack() const { return !xnnpack_weights_.empty(); }
  const float* xnnpack_weights() const { return xnnpack_weights_.data(); }
  const float* bias() const { return bias_; }
  // Bytes this conv holds besides the file's (float repacks, XNNPACK's fp32 weights).
  std::size_t prepared_bytes() const;

  bool static_input() const { return static_input_; }

  // Input frames as this conv takes them: int8 convs quantize each frame (q [in] + scale),
  // float convs keep it. `frames` rows of fp32 x -> q (+ kInt8InputPaddingBytes readable past
  // the last row) and scales; a padding frame is pad()'s. `reference`: the reference kernels
  // (the specification) instead of the dispatched ones.
  void quantize(const float* x, int frames, std::int8_t* q, float* scales,
                bool reference = false) const;
  // `frames` zero (padding) frames as quantize() makes them: dynamic, q all 0 and scale 0;
  // static, q all the zero point.
  void pad(int frames, std::int8_t* q, float* scales) const;

  // Outputs y[r] (r in [0, rows)) from input frames r .. r + span() - 1 of q/scales (int8) or
  // xf (float), into y [rows][out]; `tap_scratch`: rows * out floats.
  void run(const std::int8_t* q, const float* scales, const float* xf, int rows, float* y,
           float* tap_scratch, bool reference = false) const;

 private:
  // The XNNPACK backend's weights from the file's (int8: dequantized), in place of its own.
  DecoderConv with_xnnpack_weights(const model::TensorView& w) &&;

  int in_ = 0, out_ = 0, kernel_ = 1, dilation_ = 1, left_ = 0, right_ = 0;
  std::vector<kernels::LinearInt8> taps_;  // int8: one per tap, weights in place
  std::vector<float> float_weights_;       // float: [tap][out][in]
  std::vector<float> xnnpack_weights_;     // xnnpack: [out][tap][in], dequantized
  const float* bias_ = nullptr;            // fp32 [out] or null
  std::vector<float> static_bias_;         // static int8: the int32 bias in real units
  bool static_input_ = false;
  float input_scale_ = 0.0f;
  std::int32_t input_zero_point_ = 0;
};

}  // namespace t2mx::vq
