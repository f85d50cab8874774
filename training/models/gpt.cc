// The multi-indexing GPT (T2M-GPT's blocks, a shared base, one branch per modality) and eq. (4).
#include "training/models/gpt.h"

#include <cmath>

#include "training/models/vq_vae.h"

namespace t2mx::models {
namespace {

namespace F = torch::nn::functional;

// T2M-GPT's _init_weights: Linear and Embedding N(0, 0.02), zero biases, LayerNorm (1, 0).
// Runs inside constructors, before a shared_ptr owns the module: apply() with a Module&
// visitor walks the children without shared_from_this() (modules() would need it).
void init_gpt_weights(torch::nn::Module& module) {
  torch::NoGradGuard no_grad;
  module.apply([](torch::nn::Module& m) {
    if (auto* linear = m.as<torch::nn::LinearImpl>()) {
      torch::nn::init::normal_(linear->weight, 0.0, 0.02);
      if (linear->bias.defined()) torch::nn::init::zeros_(linear->bias);
    } else if (auto* embedding = m.as<torch::nn::EmbeddingImpl>()) {
      torch::nn::init::normal_(embedding->weight, 0.0, 0.02);
    } else if (auto* norm = m.as<torch::nn::LayerNormImpl>()) {
      torch::nn::init::ones_(norm->weight);
      torch::nn::init::zeros_(norm->bias);
    }
  });
}

torch::nn::Sequential make_blocks(const GptConfig& config, int layers) {
  torch::nn::Sequential blocks;
  for (int i = 0; i < layers; ++i) blocks->push_back(GptBlock(config));
  return blocks;
}

torch::nn::LayerNorm layer_norm(int width) {
  return torch::nn::LayerNorm(torch::nn::LayerNormOptions({width}));
}

}  // namespace

CausalSelfAttentionImpl::CausalSelfAttentionImpl(const GptConfig& c) : heads_(c.heads) {
  key = register_module("key", torch::nn::Linear(c.embed_dim, c.embed_dim));
  query = register_module("query", torch::nn::Linear(c.embed_dim, c.embed_dim));
  value = register_module("value", torch::nn::Linear(c.embed_dim, c.embed_dim));
  proj = register_module("proj", torch::nn::Linear(c.embed_dim, c.embed_dim));
  attn_drop = register_module("attn_drop", RowDropout(c.dropout));
  resid_drop = register_module("resid_drop", RowDropout(c.dropout));
}

torch::Tensor CausalSelfAttentionImpl::forward(torch::Tensor x) {
  const int64_t batch = x.size(0), length = x.size(1), width = x.size(2);
  const int64_t head_dim = width / heads_;
  auto split = [&](const torch::Tensor& t) {
    return t.view({batch, length, heads_, head_dim}).transpose(1, 2);  // (B, H, L, hd)
  };
  const torch::Tensor k = split(key(x)), q = split(query(x)), v = split(value(x));
  // Eq. (5): softmax(Q K^T / sqrt(d_k), masked to the past) V.
  torch::Tensor scores = q.matmul(k.transpose(-2, -1)) / std::sqrt(static_cast<double>(head_dim));
  const torch::Tensor future =
      torch::ones({length, length}, torch::TensorOptions().dtype(torch::kBool).device(x.device()))
          .triu(1);
  scores = attn_drop(torch::softmax(scores.masked_fill(future, -INFINITY), -1));
  return resid_drop(proj(scores.matmul(v).transpose(1, 2).reshape({batch, length, width})));
}

GptBlockImpl::GptBlockImpl(const GptConfig& c) {
  ln1 = register_module("ln1", layer_norm(c.embed_dim));
  ln2 = register_module("ln2", layer_norm(c.embed_dim));
  attn = register_module("attn", CausalSelfAttention(c));
  mlp = register_module(
      "mlp", torch::nn::Sequential(torch::nn::Linear(c.embed_dim, c.ff_multiplier * c.embed_dim),
                                   torch::nn::GELU(),
                                   torch::nn::Linear(c.ff_multiplier * c.embed_dim, c.embed_dim),
                                   RowDropout(c.dropout)));
}

torch::Tensor GptBlockImpl::forward(torch::Tensor x) {
  x = x + attn(ln1(x));
  return x + mlp->forward(ln2(x));
}

SinusoidalPositionImpl::SinusoidalPositionImpl(int block_size, int embed_dim) {
  // T2M-GPT's PE1d_sincos: even columns sin(p * w_i), odd columns cos(p * w_i),
  // w_i = exp(-2i * ln(10000) / E).
  const torch::Tensor position = torch::arange(block_size, torch::kFloat).unsqueeze(1);
  const torch::Tensor frequency =
      torch::exp(torch::arange(0, embed_dim, 2, torch::kFloat) * (-std::log(10000.0) / embed_dim));
  torch::Tensor table = torch::zeros({block_size, embed_dim});
  table.slice(1, 0, embed_dim, 2).copy_(torch::sin(position * frequency));
  table.slice(1, 1, embed_dim, 2).copy_(torch::cos(position * frequency));
  embed = register_parameter("embed", table.unsqueeze(1), /*requires_grad=*/false);
}

torch::Tensor SinusoidalPositionImpl::forward(const torch::Tensor& x) {
  return x + embed.slice(0, 0, x.size(1)).squeeze(1).unsqueeze(0);
}

GptBaseImpl::GptBaseImpl(const GptConfig& c) : config_(c) {
  if (c.plain_token_embedding) {
    tok_emb = register_module("tok_emb", torch::nn::Embedding(c.codebook_size + 2, c.embed_dim));
  } else {
    code_proj = register_module("code_proj", torch::nn::Linear(c.code_dim, c.embed_dim));
    special_emb = register_parameter("special_emb", torch::randn({2, c.embed_dim}) * 0.02);
    body_codebook = register_buffer("body_codebook", torch::zeros({c.codebook_size, c.code_dim}));
  }
  cond_emb = register_module("cond_emb", torch::nn::Linear(c.condition_dim, c.embed_dim));
  pos_embed = register_module("pos_embed", SinusoidalPosition(c.block_size, c.embed_dim));
  blocks = register_module("blocks", make_blocks(c, c.base_layers));
  drop = register_module("drop", RowDropout(c.dropout));
  init_gpt_weights(*this);
}

void GptBaseImpl::set_body_codebook(const torch::Tensor& codebook) {
  TORCH_CHECK(body_codebook.defined(), "set_body_codebook: this GPT uses plain token embedding");
  torch::NoGradGuard no_grad;
  body_codebook.copy_(codebook);
}

torch::Tensor GptBaseImpl::embed_tokens(const torch::Tensor& tokens) {
  if (config_.plain_token_embedding) return tok_emb(tokens);
  // The paper's input: codes through the frozen body codebook and a projection; END and PAD
  // rows come after the K code rows, as their ids do.
  const torch::Tensor table = torch::cat({code_proj(body_codebook), special_emb}, 0);
  return F::embedding(tokens, table);
}

torch::Tensor GptBaseImpl::forward(const torch::Tensor& text_features,
                                   const torch::Tensor& tokens) {
  TORCH_CHECK(tokens.size(1) < config_.block_size, "GPT input of ", tokens.size(1),
              " tokens exceeds block_size - 1 = ", config_.block_size - 1);
  torch::Tensor x = cond_emb(text_features).unsqueeze(1);
  if (tokens.size(1) > 0) x = torch::cat({x, embed_tokens(tokens)}, 1);
  return blocks->forward(drop(pos_embed(x)));
}

GptBranchImpl::GptBranchImpl(const GptConfig& c, int layers) {
  blocks = register_module("blocks", make_blocks(c, layers));
  ln_f = register_module("ln_f", layer_norm(c.embed_dim));
  head = register_module(
      "head",
      torch::nn::Linear(torch::nn::LinearOptions(c.embed_dim, c.codebook_size + 1).bias(false)));
  init_gpt_weights(*this);
}

torch::Tensor GptBranchImpl::forward(const torch::Tensor& base_features) {
  return head(ln_f(blocks->forward(base_features)));
}

MultiIndexGptImpl::MultiIndexGptImpl(const GptConfig& c) : config_(c) {
  trans_base = register_module("trans_base", GptBase(c));
  trans_head = register_module("trans_head", GptBranch(c, c.branch_layers));
  if (c.hand_branch)
    trans_head_hand = register_module("trans_head_hand", GptBranch(c, c.branch_layers));
  if (c.face_branch)
    trans_head_face = register_module("trans_head_face", GptBranch(c, c.branch_layers));
}

GptLogits MultiIndexGptImpl::forward(const torch::Tensor& text_features,
                                     const torch::Tensor& body_tokens) {
  const torch::Tensor features = trans_base(text_features, body_tokens);
  GptLogits out;
  out.body = trans_head(features);
  if (trans_head_hand) out.hand = trans_head_hand(features);
  if (trans_head_face) out.face = trans_head_face(features);
  return out;
}

torch::Tensor per_sample_cross_entropy(const torch::Tensor& logits, const torch::Tensor& targets,
                                       int pad) {
  const int64_t classes = logits.size(-1);
  const torch::Tensor token_loss =
      F::cross_entropy(logits.reshape({-1, classes}), targets.reshape({-1}),
                       F::CrossEntropyFuncOptions().reduction(torch::kNone).ignore_index(pad))
          .view(targets.sizes());
  const torch::Tensor counted = (targets != pad).to(logits.dtype());
  return (token_loss * counted).sum(1) / counted.sum(1).clamp_min(1.0);
}

GptLoss gpt_loss(const GptConfig& config, const GptLogits& logits, const GptTargets& targets) {
  const int pad = config.codebook_size + 1;
  GptLoss loss;
  // Eq. (4): 1/(T+1) sum_t CE per branch; hand and face only over the samples that have them.
  loss.body = per_sample_cross_entropy(logits.body, targets.body, pad).mean();
  const auto branch = [&](const torch::Tensor& branch_logits, const torch::Tensor& branch_targets,
                          const torch::Tensor& mask) {
    if (!branch_logits.defined() || !branch_targets.defined()) {
      return torch::zeros({}, logits.body.options());
    }
    return masked_sample_mean(per_sample_cross_entropy(branch_logits, branch_targets, pad), mask);
  };
  loss.hand = branch(logits.hand, targets.hand, targets.hand_mask);
  loss.face = branch(logits.face, targets.face, targets.face_mask);
  loss.total = loss.body + config.eta_hand * loss.hand + config.eta_face * loss.face;
  return loss;
}

torch::Tensor corrupt_input_tokens(const torch::Tensor& tokens, float pkeep, int codebook_size) {
  const torch::Tensor keep = torch::bernoulli(torch::full(tokens.sizes(), pkeep, torch::kFloat))
                                 .to(torch::kBool)
                                 .to(tokens.device());
  const torch::Tensor random_codes = torch::randint_like(tokens, codebook_size);
  const torch::Tensor is_code = tokens < codebook_size;
  return torch::where(keep.logical_or(is_code.logical_not()), tokens, random_codes);
}

}  // namespace t2mx::models
