// CLIP's text transformer and the loader of its weights from a TorchScript export.
#include "training/models/text_encoder.h"

#include <algorithm>
#include <cmath>
#include <map>

#include <torch/script.h>

namespace t2mx::models {
namespace {

torch::Tensor quick_gelu(const torch::Tensor& x) {
  return x * torch::sigmoid(1.702 * x);
}

}  // namespace

ClipAttentionImpl::ClipAttentionImpl(int width, int heads) : heads_(heads) {
  in_proj_weight = register_parameter("in_proj_weight", torch::empty({3 * width, width}));
  in_proj_bias = register_parameter("in_proj_bias", torch::zeros({3 * width}));
  out_proj = register_module("out_proj", torch::nn::Linear(width, width));
}

torch::Tensor ClipAttentionImpl::forward(const torch::Tensor& x, const torch::Tensor& mask) {
  const int64_t batch = x.size(0), length = x.size(1), width = x.size(2);
  const int64_t head_dim = width / heads_;
  const std::vector<torch::Tensor> qkv =
      torch::linear(x, in_proj_weight, in_proj_bias).chunk(3, -1);
  auto split = [&](const torch::Tensor& t) {
    return t.view({batch, length, heads_, head_dim}).transpose(1, 2);  // (B, H, L, hd)
  };
  const torch::Tensor q = split(qkv[0]), k = split(qkv[1]), v = split(qkv[2]);
  torch::Tensor scores = q.matmul(k.transpose(-2, -1)) / std::sqrt(static_cast<double>(head_dim));
  scores = torch::softmax(scores + mask, -1);
  return out_proj(scores.matmul(v).transpose(1, 2).reshape({batch, length, width}));
}

ClipMlpImpl::ClipMlpImpl(int width) {
  c_fc = register_module("c_fc", torch::nn::Linear(width, 4 * width));
  c_proj = register_module("c_proj", torch::nn::Linear(4 * width, width));
}

torch::Tensor ClipMlpImpl::forward(const torch::Tensor& x) {
  return c_proj(quick_gelu(c_fc(x)));
}

ClipResidualBlockImpl::ClipResidualBlockImpl(int width, int heads) {
  ln_1 = register_module("ln_1", torch::nn::LayerNorm(torch::nn::LayerNormOptions({width})));
  attn = register_module("attn", ClipAttention(width, heads));
  ln_2 = register_module("ln_2", torch::nn::LayerNorm(torch::nn::LayerNormOptions({width})));
  mlp = register_module("mlp", ClipMlp(width));
}

torch::Tensor ClipResidualBlockImpl::forward(const torch::Tensor& x, const torch::Tensor& mask) {
  const torch::Tensor h = x + attn(ln_1(x), mask);
  return h + mlp(ln_2(h));
}

ClipTransformerImpl::ClipTransformerImpl(int width, int layers, int heads) {
  resblocks = register_module("resblocks", torch::nn::ModuleList());
  for (int i = 0; i < layers; ++i) resblocks->push_back(ClipResidualBlock(width, heads));
}

torch::Tensor ClipTransformerImpl::forward(torch::Tensor x, const torch::Tensor& mask) {
  for (const auto& block : *resblocks) x = block->as<ClipResidualBlockImpl>()->forward(x, mask);
  return x;
}

ClipTextEncoderImpl::ClipTextEncoderImpl(const TextEncoderConfig& config) : config_(config) {
  const int w = config.width;
  token_embedding = register_module("token_embedding", torch::nn::Embedding(config.vocab_size, w));
  positional_embedding =
      register_parameter("positional_embedding", torch::empty({config.context_length, w}));
  transformer = register_module("transformer", ClipTransformer(w, config.layers, config.heads));
  ln_final = register_module("ln_final", torch::nn::LayerNorm(torch::nn::LayerNormOptions({w})));
  text_projection = register_parameter("text_projection", torch::empty({w, config.output_dim}));
  causal_mask_ = torch::full({config.context_length, config.context_length},
                             -std::numeric_limits<float>::infinity())
                     .triu(1);

  // CLIP's initialize_parameters().
  torch::NoGradGuard no_grad;
  const double attn_std = std::pow(w, -0.5);
  const double proj_std = attn_std * std::pow(2.0 * config.layers, -0.5);
  const double fc_std = std::pow(2.0 * w, -0.5);
  torch::nn::init::normal_(token_embedding->weight, 0.0, 0.02);
  torch::nn::init::normal_(positional_embedding, 0.0, 0.01);
  for (const auto& item : *transformer->resblocks) {
    auto* block = item->as<ClipResidualBlockImpl>();
    torch::nn::init::normal_(block->attn->in_proj_weight, 0.0, attn_std);
    torch::nn::init::normal_(block->attn->out_proj->weight, 0.0, proj_std);
    torch::nn::init::zeros_(block->attn->out_proj->bias);
    torch::nn::init::normal_(block->mlp->c_fc->weight, 0.0, fc_std);
    torch::nn::init::normal_(block->mlp->c_proj->weight, 0.0, proj_std);
  }
  torch::nn::init::normal_(text_projection, 0.0, attn_std);
  if (!config.trainable) {
    for (auto& p : parameters()) p.set_requires_grad(false);
  }
}

torch::Tensor ClipTextEncoderImpl::token_features(const torch::Tensor& ids) {
  const int64_t length = ids.size(1);
  torch::Tensor x = token_embedding(ids) + positional_embedding.slice(0, 0, length);
  x = transformer(x, causal_mask_.slice(0, 0, length).slice(1, 0, length).to(x.device()));
  return ln_final(x);
}

torch::Tensor ClipTextEncoderImpl::forward(const torch::Tensor& ids,
                                           const torch::Tensor& eot_index) {
  // Causal attention: positions after the last EOT cannot change any feature taken at an EOT,
  // so only the first max(eot) + 1 columns are computed (exact, and ~5x cheaper for captions).
  const int64_t used = std::min<int64_t>(ids.size(1), eot_index.max().item<int64_t>() + 1);
  const torch::Tensor features = token_features(ids.slice(1, 0, used));
  const torch::Tensor rows = torch::arange(ids.size(0), eot_index.options());
  return features.index({rows, eot_index}).matmul(text_projection);
}

torch::Tensor ClipTextEncoderImpl::encode_text(const torch::Tensor& ids) {
  return forward(ids, ids.argmax(-1));
}

ClipBatch clip_batch(const std::vector<text::ClipContext>& contexts) {
  const int64_t batch = static_cast<int64_t>(contexts.size());
  ClipBatch out;
  out.ids = torch::zeros({batch, text::kClipContextLength}, torch::kLong);
  out.eot_index = torch::zeros({batch}, torch::kLong);
  auto ids = out.ids.accessor<int64_t, 2>();
  auto eot = out.eot_index.accessor<int64_t, 1>();
  for (int64_t b = 0; b < batch; ++b) {
    for (int i = 0; i < text::kClipContextLength; ++i) ids[b][i] = contexts[b].ids[i];
    eot[b] = contexts[b].eot_index;
  }
  return out;
}

Status load_clip_text_torchscript(ClipTextEncoder& encoder, const std::string& path) {
  std::map<std::string, torch::Tensor> source;
  try {
    torch::jit::Module script = torch::jit::load(path);
    for (const auto& p : script.named_parameters(/*recurse=*/true)) source[p.name] = p.value;
  } catch (const c10::Error& e) {
    return Status::error(StatusCode::kInvalidFile, "%s: not a TorchScript file (%.120s)",
                         path.c_str(), e.what_without_backtrace());
  }
  const auto find = [&](const std::string& name) -> const torch::Tensor* {
    for (const char* prefix : {"", "text.", "model."}) {
      auto it = source.find(prefix + name);
      if (it != source.end()) return &it->second;
    }
    return nullptr;
  };
  std::vector<std::pair<torch::Tensor, torch::Tensor>> copies;
  for (const auto& p : encoder->named_parameters(/*recurse=*/true)) {
    const torch::Tensor* found = find(p.key());
    if (found == nullptr) {
      return Status::error(StatusCode::kInvalidFile, "%s: parameter '%s' missing", path.c_str(),
                           p.key().c_str());
    }
    if (found->sizes() != p.value().sizes()) {
      return Status::error(StatusCode::kInvalidFile,
                           "%s: parameter '%s' has shape %s, the encoder wants %s", path.c_str(),
                           p.key().c_str(), c10::str(found->sizes()).c_str(),
                           c10::str(p.value().sizes()).c_str());
    }
    copies.emplace_back(p.value(), *found);
  }
  torch::NoGradGuard no_grad;
  for (auto& [target, value] : copies) target.copy_(value.to(torch::kFloat));
  return Status::success();
}

}  // namespace t2mx::models
