// The multi-indexing GPT of paper §3.2 and its loss, eq. (4); with no hand/face branch it is
// T2M-GPT's single-branch Text2Motion_Transformer (the ablation, and imported T2M-GPT models).
//
// Sequence: position 0 is the condition (cond_emb(text feature)), positions 1..T the previous
// body tokens; output position t predicts token t (position T predicts END). Body tokens enter
// either through the frozen body codebook and a learned projection (the paper; END and PAD have
// learned vectors) or through a plain table `tok_emb` (T2M-GPT). Fixed sinusoidal positions.
// Each branch (body, hand, face) has its own pre-LN blocks, ln_f and a K+1-way head (K = END);
// hand and face are predicted from the body history only.
//
// Names mirror T2M-GPT minus the `trans` prefix of its checkpoint: trans_base.{tok_emb,cond_emb,
// pos_embed.embed,blocks.{i}.{ln1,ln2,attn.{key,query,value,proj},mlp.{0,2}}}, trans_head.{blocks,
// ln_f,head} (the body branch); the others are trans_head_hand, trans_head_face; the paper's
// input is trans_base.{code_proj,special_emb} and the buffer trans_base.body_codebook. T2M-GPT
// keys with no counterpart (an importer drops them): trans_base.pos_embedding.weight (unused
// there) and blocks.{i}.attn.mask (the causal mask, built on the fly here).
#pragma once

#include <torch/torch.h>

#include "training/models/model_config.h"
#include "training/models/row_dropout.h"

namespace t2mx::models {

class CausalSelfAttentionImpl : public torch::nn::Module {
 public:
  explicit CausalSelfAttentionImpl(const GptConfig& config);
  torch::Tensor forward(torch::Tensor x);  // (B, L, E), eq. (5) with the causal mask M

  torch::nn::Linear key{nullptr}, query{nullptr}, value{nullptr}, proj{nullptr};
  RowDropout attn_drop{nullptr}, resid_drop{nullptr};

 private:
  int heads_;
};
TORCH_MODULE(CausalSelfAttention);

// Pre-LN block: x + attn(ln1(x)); x + mlp(ln2(x)); mlp = Linear, GELU, Linear, Dropout.
class GptBlockImpl : public torch::nn::Module {
 public:
  explicit GptBlockImpl(const GptConfig& config);
  torch::Tensor forward(torch::Tensor x);

  torch::nn::LayerNorm ln1{nullptr}, ln2{nullptr};
  CausalSelfAttention attn{nullptr};
  torch::nn::Sequential mlp{nullptr};
};
TORCH_MODULE(GptBlock);

// T2M-GPT's PositionEmbedding: a fixed sin/cos table `embed` (block_size, 1, E), kept as a
// parameter that does not require grad (as T2M-GPT, so the key exists in both).
class SinusoidalPositionImpl : public torch::nn::Module {
 public:
  SinusoidalPositionImpl(int block_size, int embed_dim);
  torch::Tensor forward(const torch::Tensor& x);  // x (B, L, E) + embed[:L]

  torch::Tensor embed;
};
TORCH_MODULE(SinusoidalPosition);

class GptBaseImpl : public torch::nn::Module {
 public:
  explicit GptBaseImpl(const GptConfig& config);
  // text_features (B, condition_dim); tokens (B, T) int64 in [0, K+1], T < block_size.
  // Returns (B, T + 1, E).
  torch::Tensor forward(const torch::Tensor& text_features, const torch::Tensor& tokens);
  // (B, T) ids -> (B, T, E) input embeddings.
  torch::Tensor embed_tokens(const torch::Tensor& tokens);
  // Copies the (trained, frozen) body codebook (K, code_dim) into the buffer.
  void set_body_codebook(const torch::Tensor& codebook);

  torch::nn::Embedding tok_emb{nullptr};  // plain_token_embedding only: (K + 2, E)
  torch::nn::Linear code_proj{nullptr};   // paper input: code_dim -> E
  torch::Tensor special_emb;              // paper input: (2, E) for END, PAD
  torch::Tensor body_codebook;            // paper input: (K, code_dim) buffer, no grad
  torch::nn::Linear cond_emb{nullptr};
  SinusoidalPosition pos_embed{nullptr};
  torch::nn::Sequential blocks{nullptr};
  RowDropout drop{nullptr};

 private:
  GptConfig config_;
};
TORCH_MODULE(GptBase);

class GptBranchImpl : public torch::nn::Module {
 public:
  GptBranchImpl(const GptConfig& config, int layers);
  torch::Tensor forward(const torch::Tensor& base_features);  // -> (B, L, K + 1) logits

  torch::nn::Sequential blocks{nullptr};
  torch::nn::LayerNorm ln_f{nullptr};
  torch::nn::Linear head{nullptr};
};
TORCH_MODULE(GptBranch);

struct GptLogits {
  torch::Tensor body;  // (B, T + 1, K + 1)
  torch::Tensor hand;  // undefined without a hand branch
  torch::Tensor face;  // undefined without a face branch
};

class MultiIndexGptImpl : public torch::nn::Module {
 public:
  explicit MultiIndexGptImpl(const GptConfig& config);
  GptLogits forward(const torch::Tensor& text_features, const torch::Tensor& body_tokens);

  const GptConfig& config() const { return config_; }
  // Data-parallel training: the batch forward() sees is `rows` of a global batch, so every
  // dropout mask is the global batch's (row_dropout.h). Borrowed; nullptr: the whole batch.
  void set_batch_rows(const BatchRows* rows) { set_dropout_rows(*this, rows); }
  int end_token() const { return config_.codebook_size; }
  int pad_token() const { return config_.codebook_size + 1; }

  GptBase trans_base{nullptr};
  GptBranch trans_head{nullptr};       // body
  GptBranch trans_head_hand{nullptr};  // null when config.hand_branch is false
  GptBranch trans_head_face{nullptr};  // null when config.face_branch is false

 private:
  GptConfig config_;
};
TORCH_MODULE(MultiIndexGpt);

// Targets of one batch: each (B, T + 1) int64, codes then END then PAD; the masks (B) bool say
// which samples carry that modality (undefined = all).
struct GptTargets {
  torch::Tensor body;
  torch::Tensor hand;
  torch::Tensor face;
  torch::Tensor hand_mask;
  torch::Tensor face_mask;
};

struct GptLoss {
  torch::Tensor total;  // body + eta_hand * hand + eta_face * face
  torch::Tensor body;
  torch::Tensor hand;  // 0 when there is no hand branch or no sample has a hand
  torch::Tensor face;
};

// Eq. (4): per branch, cross-entropy over each sample's non-PAD positions (its T + 1 targets),
// averaged over the samples that have the modality. A sample without a modality gives exactly
// zero gradient to that branch.
GptLoss gpt_loss(const GptConfig& config, const GptLogits& logits, const GptTargets& targets);

// T2M-GPT's input corruption: each code (< K) is kept with probability `pkeep`, else replaced
// by a uniform random code; END and PAD stay. Uses torch's global generator.
torch::Tensor corrupt_input_tokens(const torch::Tensor& tokens, float pkeep, int codebook_size);

// Per-sample mean cross-entropy over positions whose target is not `pad`: (B).
torch::Tensor per_sample_cross_entropy(const torch::Tensor& logits, const torch::Tensor& targets,
                                       int pad);

}  // namespace t2mx::models
