// The VQ decoders of the runtime: T2M-GPT's decoder (conv_in, ReLU, stages of residual blocks,
// x2 upsampling and a conv, conv_mid, ReLU, conv_out) run token by token. A frame is released
// as soon as no future token can change it: each convolution waits for the `right` frames of
// look-ahead its padding gives it (symmetric decoders: half the kernel's reach at every layer;
// causal ones: the file's lookahead_frames), and when the motion ends the missing frames are
// the zero padding the offline decoder sees. Every convolution computes each output once, in
// the same operations as the whole-sequence decode, so the released frames ARE the offline
// frames, bit for bit (tests/vq compares them with reference_decode()).
//
// DecoderModel: one modality's decoder prepared from the file (read-only, shared by every
// session and thread). StreamingDecoder: one motion's state in caller memory (state_bytes()),
// heap-free.
//
// With DecoderBackend::kXnnpack (decoder_conv.h) each StreamingDecoder makes its own XNNPACK
// operator per convolution at create(), in its memory (state_bytes() counts what XNNPACK
// allocates for them, measured when the model was prepared), set up once on the convolution's
// history window; a push runs the operator over the whole window (span - 1 + rows per push),
// and the rows not yet final are dropped. The frames are then the float decode of the
// dequantized weights (reference_decode() of the same DecoderModel), within float rounding,
// not bit for bit: XNNPACK sums in its own order.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "platform/thread_pool.h"
#include "runtime/core/result.h"
#include "runtime/vq/decoder_conv.h"
#include "schemas/t2mx_model_generated.h"

namespace t2mx::vq {

// One operation of the decoder chain.
struct DecoderOp {
  enum class Kind { kConv, kRelu, kResBlock, kUpsample2 };
  Kind kind = Kind::kConv;
  int conv = -1;   // kConv: its conv; kResBlock: conv1 (k3, dilated)
  int conv2 = -1;  // kResBlock: conv2 (k1)
  int width = 0;   // channels entering the op
  int rate = 1;    // rows per token entering the op (1, 2, 4, ...)
};

class DecoderModel {
 public:
  // From a verified modality. Errors: kFailedPrecondition for a quantization the decoders do
  // not run (int8 convs need dynamic per-frame input and fp32 output), or for kXnnpack when
  // XNNPACK cannot run here or its memory cannot be routed into arenas.
  static Result<DecoderModel> prepare(const fb::Modality& modality,
                                      DecoderBackend backend = DecoderBackend::kT2mx);

  DecoderBackend backend() const { return backend_; }
  // Bytes the prepared decoder holds besides the file (float repacks; XNNPACK's fp32 weights).
  std::size_t prepared_bytes() const;
  // kXnnpack: the bytes XNNPACK allocates for one session's operator of conv `index` (its packed
  // weights and indirection buffer), part of StreamingDecoder::state_bytes(); else 0.
  std::size_t xnnpack_operator_bytes(int index) const {
    return xnnpack_bytes_.empty() ? 0 : xnnpack_bytes_[static_cast<std::size_t>(index)];
  }

  int feature_dim() const { return feature_dim_; }
  int code_dim() const { return code_dim_; }
  int codebook_size() const { return codebook_size_; }
  int frames_per_token() const { return frames_per_token_; }
  // Frames a released frame waits for after its own token's frames (the decoder's look-ahead,
  // in frames): 0 for a strictly causal decoder.
  int lookahead_frames() const { return lookahead_frames_; }
  // The codebook vector of token `id` (fp32 or fp16 in the file) into out [code_dim].
  void code_vector(int id, float* out) const;
  const float* mean() const { return mean_; }
  const float* stddev() const { return std_; }
  const std::vector<DecoderConv>& convs() const { return convs_; }
  const std::vector<DecoderOp>& ops() const { return ops_; }

 private:
  int feature_dim_ = 0, code_dim_ = 0, codebook_size_ = 0, frames_per_token_ = 1;
  int lookahead_frames_ = 0;
  fb::DType codebook_dtype_ = fb::DType::FP32;
  const void* codebook_ = nullptr;
  const float* mean_ = nullptr;
  const float* std_ = nullptr;
  std::vector<DecoderConv> convs_;
  std::vector<DecoderOp> ops_;
  DecoderBackend backend_ = DecoderBackend::kT2mx;
  std::vector<std::size_t> xnnpack_bytes_;  // per conv
};

// Where released frames go: `frames` rows of feature_dim() normalised features (the model's
// mean / std turn them into raw features: raw = f * std + mean).
using FrameSink = void (*)(void* context, const float* frames, int count);

class StreamingDecoder {
 public:
  // Bytes of state one motion needs (alignment 64).
  static std::size_t state_bytes(const DecoderModel& model);

  // Binds `memory` (state_bytes, 64-byte aligned; borrowed) and starts a motion. `pool` (may
  // be null; borrowed) runs the XNNPACK backend's operators; t2mx's own convs run on the
  // calling thread. The XNNPACK backend makes its operators here, in `memory`: the only step
  // that may fail for lack of it besides the size check (kArenaExhausted).
  static Result<StreamingDecoder> create(const DecoderModel& model, void* memory, std::size_t bytes,
                                         platform::ThreadPool* pool = nullptr);

  // Starts a new motion (the state is reset; nothing is released).
  void reset();
  // Decodes one more token (a code id in [0, K)) and releases the frames now final.
  Status push(int token, FrameSink sink, void* context);
  // The motion ended: releases the remaining frames (the zero padding after the last token).
  // Further pushes need reset().
  Status finish(FrameSink sink, void* context);

  int tokens() const { return tokens_; }
  int released_frames() const { return released_; }

 private:
  struct ConvState;
  struct OpState;
  StreamingDecoder() = default;
  void push_rows(int op, const float* rows, int n, FrameSink sink, void* context);
  void emit(const float* rows, int n, FrameSink sink, void* context);

  const DecoderModel* model_ = nullptr;
  platform::ThreadPool* pool_ = nullptr;
  ConvState* convs_ = nullptr;  // one per DecoderModel conv
  OpState* ops_ = nullptr;      // one per op
  float* tap_scratch_ = nullptr;
  float* code_ = nullptr;
  int tokens_ = 0, released_ = 0;
  bool finished_ = false;
};

// Sees every convolution reference_decode() runs (the converter's per-conv SQNR): `conv` is
// the index in DecoderModel::convs(), `x` its input with the zero padding around it
// (frames + span - 1 rows of in), `y` its output (frames rows of out).
class ConvObserver {
 public:
  virtual ~ConvObserver() = default;
  virtual void on_conv(int conv, const float* x, int frames, const float* y) = 0;
};

// The whole-sequence decode of `tokens` (count of them) with the reference kernels and plain
// arrays, zero padding at both ends of every convolution: the specification the streaming
// decoder must match bit for bit. Allocates (test and tool use). frames out:
// count * frames_per_token rows of feature_dim() normalised features. `observer` (may be null)
// sees each convolution.
Result<std::vector<float>> reference_decode(const DecoderModel& model, const int* tokens, int count,
                                            ConvObserver* observer = nullptr);

}  // namespace t2mx::vq
