// CLIP's text transformer in LibTorch: token + learned positional embedding over the 77-token
// context (ids from runtime/text ClipTokenizer), causal pre-LN residual attention blocks with
// QuickGELU MLPs, ln_final, and the feature at the end-of-text token times text_projection.
//
// Parameter names are CLIP's own (token_embedding.weight, positional_embedding,
// transformer.resblocks.{i}.{ln_1,attn.in_proj_weight,attn.in_proj_bias,attn.out_proj,ln_2,
// mlp.c_fc,mlp.c_proj}, ln_final, text_projection), so real weights load by name.
//
// Real CLIP weights: export the text part to TorchScript once with Python (OpenAI's `clip`
// package), then load_clip_text_torchscript():
//
//   import torch, clip
//   m, _ = clip.load("ViT-B/32", device="cpu", jit=False)
//   class ClipText(torch.nn.Module):
//       def __init__(s, m):
//           super().__init__()
//           s.token_embedding, s.positional_embedding = m.token_embedding, m.positional_embedding
//           s.transformer, s.ln_final, s.text_projection = m.transformer, m.ln_final,
//           m.text_projection
//       def forward(s, ids):
//           x = s.token_embedding(ids) + s.positional_embedding
//           x = s.transformer(x.permute(1, 0, 2)).permute(1, 0, 2)
//           x = s.ln_final(x)
//           return x[torch.arange(x.shape[0]), ids.argmax(-1)] @ s.text_projection
//   torch.jit.trace(ClipText(m).float(), clip.tokenize(["a person walks"])).save("clip_text.pt")
//
// The loader reads only named parameters (not the traced code), so a script of the whole CLIP
// model works too (its `visual.*` parameters are ignored).
#pragma once

#include <string>
#include <vector>

#include <torch/torch.h>

#include "runtime/core/status.h"
#include "runtime/text/clip_tokenizer.h"
#include "training/models/model_config.h"

namespace t2mx::models {

// Multi-head self-attention with PyTorch nn.MultiheadAttention's parameter names.
class ClipAttentionImpl : public torch::nn::Module {
 public:
  ClipAttentionImpl(int width, int heads);
  // x (B, L, W); mask (L, L) additive (-inf above the diagonal).
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& mask);

  torch::Tensor in_proj_weight;  // (3W, W): query, key, value rows
  torch::Tensor in_proj_bias;    // (3W)
  torch::nn::Linear out_proj{nullptr};

 private:
  int heads_;
};
TORCH_MODULE(ClipAttention);

class ClipMlpImpl : public torch::nn::Module {
 public:
  explicit ClipMlpImpl(int width);
  torch::Tensor forward(const torch::Tensor& x);  // c_proj(QuickGELU(c_fc(x)))

  torch::nn::Linear c_fc{nullptr};
  torch::nn::Linear c_proj{nullptr};
};
TORCH_MODULE(ClipMlp);

class ClipResidualBlockImpl : public torch::nn::Module {
 public:
  ClipResidualBlockImpl(int width, int heads);
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& mask);

  torch::nn::LayerNorm ln_1{nullptr};
  ClipAttention attn{nullptr};
  torch::nn::LayerNorm ln_2{nullptr};
  ClipMlp mlp{nullptr};
};
TORCH_MODULE(ClipResidualBlock);

class ClipTransformerImpl : public torch::nn::Module {
 public:
  ClipTransformerImpl(int width, int layers, int heads);
  torch::Tensor forward(torch::Tensor x, const torch::Tensor& mask);

  torch::nn::ModuleList resblocks{nullptr};
};
TORCH_MODULE(ClipTransformer);

class ClipTextEncoderImpl : public torch::nn::Module {
 public:
  explicit ClipTextEncoderImpl(const TextEncoderConfig& config);

  // ids (B, context_length) int64; eot_index (B) int64: where each text's <|endoftext|> is.
  // Returns (B, output_dim). Frozen (config.trainable false): no parameter requires grad.
  torch::Tensor forward(const torch::Tensor& ids, const torch::Tensor& eot_index);
  // CLIP's encode_text(): the feature at argmax(ids) (<|endoftext|> has the largest id).
  torch::Tensor encode_text(const torch::Tensor& ids);
  // Per-position features after ln_final, (B, L, W) (for tests and attention probes).
  torch::Tensor token_features(const torch::Tensor& ids);

  const TextEncoderConfig& config() const { return config_; }

  torch::nn::Embedding token_embedding{nullptr};
  torch::Tensor positional_embedding;  // (L, W)
  ClipTransformer transformer{nullptr};
  torch::nn::LayerNorm ln_final{nullptr};
  torch::Tensor text_projection;  // (W, output_dim)

 private:
  TextEncoderConfig config_;
  torch::Tensor causal_mask_;  // (L, L)
};
TORCH_MODULE(ClipTextEncoder);

struct ClipBatch {
  torch::Tensor ids;        // (B, 77) int64
  torch::Tensor eot_index;  // (B) int64
};
// Stacks tokenizer contexts into a batch (copies; the contexts may go away afterwards).
ClipBatch clip_batch(const std::vector<text::ClipContext>& contexts);

// Copies every parameter of `encoder` from the TorchScript file at `path` by CLIP's names
// (an optional leading "text." or "model." is accepted). Fails, naming the key, when one is
// missing or has another shape; nothing is copied unless all match. Parameters of the file that
// the encoder lacks are ignored.
Status load_clip_text_torchscript(ClipTextEncoder& encoder, const std::string& path);

}  // namespace t2mx::models
