// The VQ-VAE experts of paper §3.1: T2M-GPT's 1-D convolutional encoder and decoder
// (REFERENCE.md), the EMA quantizer with dead-code reset, and the loss of eq. (2)-(3).
//
// Parameter names mirror T2M-GPT's state dict minus the `vqvae.` prefix (encoder.model.0,
// encoder.model.{2,3}.{0,1}, decoder.model..., quantizer.codebook), so an importer maps keys 1:1.
// Extra buffers kept for exact resumption: quantizer.code_sum, quantizer.code_count,
// quantizer.initialized (T2M-GPT does not save them; an importer sets code_sum = codebook,
// code_count = 1, initialized = 1).
//
// Layout: motion is (batch, frames, features) as the data gives it; latents are
// (batch, code_dim, tokens) as the convolutions want them. Modules are LibTorch holders
// (shared ownership); outputs are fresh tensors owned by the caller.
#pragma once

#include <torch/torch.h>

#include "training/models/batch_collective.h"
#include "training/models/model_config.h"
#include "training/models/vq_lookahead.h"

namespace t2mx::models {

// A nn::Sequential that can itself sit in a Sequential (LibTorch's forward() is a template):
// T2M-GPT nests one per down/up stage, so keys read `model.2.0.weight`.
class SequentialStageImpl : public torch::nn::SequentialImpl {
 public:
  using SequentialImpl::SequentialImpl;
  torch::Tensor forward(torch::Tensor x) { return SequentialImpl::forward(x); }
};
TORCH_MODULE(SequentialStage);

// torch.nn.Conv1d with explicit left/right padding (symmetric or causal). Registers `weight`
// (out, in, kernel) and `bias` (out) itself so its keys are those of torch.nn.Conv1d.
class PaddedConv1dImpl : public torch::nn::Module {
 public:
  PaddedConv1dImpl(int in_channels, int out_channels, int kernel, int stride, int dilation,
                   ConvPad pad);
  torch::Tensor forward(torch::Tensor x);

  torch::Tensor weight;
  torch::Tensor bias;

 private:
  int stride_;
  int dilation_;
  ConvPad pad_;
};
TORCH_MODULE(PaddedConv1d);

// T2M-GPT's pre-activation residual block: x + conv2(relu(conv1(relu(x)))), conv1 k3 dilated.
class ResConv1DBlockImpl : public torch::nn::Module {
 public:
  ResConv1DBlockImpl(const VqConfig& config, int width, int dilation);
  torch::Tensor forward(torch::Tensor x);

  PaddedConv1d conv1{nullptr};
  PaddedConv1d conv2{nullptr};
};
TORCH_MODULE(ResConv1DBlock);

// `depth` residual blocks with dilations growth^(depth-1) .. 1 (T2M-GPT's reversed order).
class Resnet1DImpl : public torch::nn::Module {
 public:
  Resnet1DImpl(const VqConfig& config, int width);
  torch::Tensor forward(torch::Tensor x);

  torch::nn::Sequential model{nullptr};
};
TORCH_MODULE(Resnet1D);

// (B, input_dim, T) -> (B, code_dim, T / 2^down_t).
class VqEncoderImpl : public torch::nn::Module {
 public:
  explicit VqEncoderImpl(const VqConfig& config);
  torch::Tensor forward(torch::Tensor x);

  torch::nn::Sequential model{nullptr};
};
TORCH_MODULE(VqEncoder);

// (B, code_dim, T') -> (B, input_dim, T' * 2^down_t).
class VqDecoderImpl : public torch::nn::Module {
 public:
  explicit VqDecoderImpl(const VqConfig& config);
  torch::Tensor forward(torch::Tensor x);

  torch::nn::Sequential model{nullptr};
};
TORCH_MODULE(VqDecoder);

struct QuantizerOutput {
  torch::Tensor quantized;     // (B, d, T'): latents + sg(codewords - latents), straight-through
  torch::Tensor latents;       // (B, d, T'): the encoder output z
  torch::Tensor codewords;     // (B, d, T'): the nearest codebook vectors, detached
  torch::Tensor codes;         // (B, T') int64
  torch::Tensor perplexity;    // scalar: exp(entropy) of this batch's (masked) code histogram
  torch::Tensor active_codes;  // scalar: codes whose EMA count is >= 1 (used recently)
};

// Nearest-neighbour quantizer whose codebook follows an exponential moving average of the
// latents assigned to each code (T2M-GPT's QuantizeEMAReset): in training mode, forward() updates
//   code_sum   <- mu * code_sum   + (1 - mu) * sum of latents assigned to each code
//   code_count <- mu * code_count + (1 - mu) * number of latents assigned to each code
//   codebook   <- code_sum / code_count          where code_count >= 1
//                 a random latent of this batch   elsewhere (dead-code reset)
// The first training batch initialises the codebook from its latents. Eq. (2)'s codebook term
// ||sg[z] - z_hat|| is replaced by this update (as T2M-GPT), so only the commitment term trains z.
class EmaQuantizerImpl : public torch::nn::Module {
 public:
  EmaQuantizerImpl(int codebook_size, int code_dim, float decay);

  // latents (B, d, T'); sample_mask (B) bool, undefined = all: only masked-in samples update
  // the codebook and count in the perplexity.
  QuantizerOutput forward(const torch::Tensor& latents, const torch::Tensor& sample_mask = {});
  // (N, d) -> (N) nearest code ids.
  torch::Tensor quantize(const torch::Tensor& flat) const;
  // ids of any shape -> (..., d) codebook vectors.
  torch::Tensor dequantize(const torch::Tensor& codes) const;
  // The EMA update and dead-code reset for latents `flat` (N, d) assigned `codes` (N).
  void update_codebook(const torch::Tensor& flat, const torch::Tensor& codes);
  // Data-parallel training: in training mode the latents of the global batch (every process's
  // rows, through `collective`) are quantized and give the codebook's initialisation, EMA
  // statistics, dead-code reset and perplexity, so every process keeps the codebook of one
  // process with the whole batch; this process's rows take their codes. nullptr (the default):
  // this process's rows are the batch. Borrowed.
  void set_collective(const BatchCollective* collective) { collective_ = collective; }

  int codebook_size() const { return codebook_size_; }
  int code_dim() const { return code_dim_; }

  torch::Tensor codebook;     // (K, d) buffer, saved (T2M-GPT's key)
  torch::Tensor code_sum;     // (K, d) buffer
  torch::Tensor code_count;   // (K) buffer
  torch::Tensor initialized;  // scalar buffer: 1 once the codebook was initialised

 private:
  // x repeated (with small noise) until it has at least K rows.
  torch::Tensor tile(const torch::Tensor& flat) const;

  int codebook_size_;
  int code_dim_;
  float decay_;
  const BatchCollective* collective_ = nullptr;
};
TORCH_MODULE(EmaQuantizer);

struct VqOutput {
  torch::Tensor reconstruction;  // (B, T, D)
  QuantizerOutput quantizer;
};

// One expert: encoder, quantizer, decoder. Input length must be a multiple of 2^down_t.
class VqVaeImpl : public torch::nn::Module {
 public:
  explicit VqVaeImpl(const VqConfig& config);

  // motion (B, T, D); sample_mask (B) bool or undefined (see EmaQuantizer::forward).
  VqOutput forward(const torch::Tensor& motion, const torch::Tensor& sample_mask = {});
  // (B, T, D) -> (B, T') token ids.
  torch::Tensor encode(const torch::Tensor& motion);
  // (B, T') token ids -> (B, T' * U, D).
  torch::Tensor decode(const torch::Tensor& codes);
  // (B, d, T') latents -> (B, T' * U, D).
  torch::Tensor decode_latents(const torch::Tensor& latents);

  const VqConfig& config() const { return config_; }

  VqEncoder encoder{nullptr};
  EmaQuantizer quantizer{nullptr};
  VqDecoder decoder{nullptr};

 private:
  VqConfig config_;
};
TORCH_MODULE(VqVae);

struct VqLoss {
  torch::Tensor total;           // reconstruction + beta * commitment + alpha * velocity
  torch::Tensor reconstruction;  // smooth L1 over all features
  torch::Tensor commitment;      // mse(z, sg(z_hat))
  torch::Tensor velocity;        // smooth L1 over the velocity block (0 when alpha = 0)
};

// Eq. (2)-(3), each term averaged over the samples whose modality is present and high-quality
// (`sample_mask` (B) bool; undefined = all). Masked-out samples contribute exactly zero gradient.
VqLoss vq_loss(const VqConfig& config, const torch::Tensor& motion, const VqOutput& output,
               const torch::Tensor& sample_mask = {});

// Mean of `per_sample` (B) over the samples where `mask` (B bool) is set (all when undefined);
// 0 (still attached to the graph) when none is. Masked-out entries get exactly zero gradient.
torch::Tensor masked_sample_mean(const torch::Tensor& per_sample, const torch::Tensor& mask);

}  // namespace t2mx::models
