// Shape inference and name-by-name copying of T2M-GPT weights into our modules.
#include "training/import_t2mgpt/t2mgpt_mapping.h"

#include <map>
#include <set>

namespace t2mx::import_t2mgpt {
namespace {

constexpr const char* kVqPrefix = "vqvae.";

using TensorIndex = std::map<std::string, const torch::Tensor*>;

TensorIndex index_of(const StateDict& state) {
  TensorIndex index;
  for (const auto& entry : state) index[entry.first] = &entry.second;
  return index;
}

Result<const torch::Tensor*> require(const TensorIndex& index, const std::string& key, int rank,
                                     const char* what) {
  auto it = index.find(key);
  if (it == index.end()) {
    return Status::error(StatusCode::kInvalidFile, "%s: missing key '%s'", what, key.c_str());
  }
  if (it->second->dim() != rank) {
    return Status::error(StatusCode::kInvalidFile, "%s: key '%s' has shape %s, expected rank %d",
                         what, key.c_str(), shape_text(it->second->sizes()).c_str(), rank);
  }
  return it->second;
}

int count_present(const TensorIndex& index, const std::string& before, int first,
                  const std::string& after) {
  int n = 0;
  while (index.count(before + std::to_string(first + n) + after) != 0) ++n;
  return n;
}

// The copy shared by both models: ours[name] <- theirs[prefix + name] for every parameter and
// buffer except `derived` (set by the caller); then every key of theirs must have been used or
// be in `dropped`.
Status copy_by_name(const StateDict& state, torch::nn::Module* module, const std::string& prefix,
                    const std::set<std::string>& derived,
                    const std::function<bool(const std::string&)>& dropped, const char* what) {
  const TensorIndex index = index_of(state);
  std::set<std::string> used;
  torch::NoGradGuard no_grad;
  auto copy_all = [&](const torch::OrderedDict<std::string, torch::Tensor>& ours) -> Status {
    for (const auto& item : ours) {
      if (derived.count(item.key()) != 0) continue;
      const std::string key = prefix + item.key();
      auto it = index.find(key);
      if (it == index.end()) {
        return Status::error(StatusCode::kInvalidFile, "%s: missing key '%s' (shape %s expected)",
                             what, key.c_str(), shape_text(item.value().sizes()).c_str());
      }
      const torch::Tensor& theirs = *it->second;
      if (theirs.sizes() != item.value().sizes()) {
        return Status::error(StatusCode::kInvalidFile, "%s: key '%s' has shape %s, expected %s",
                             what, key.c_str(), shape_text(theirs.sizes()).c_str(),
                             shape_text(item.value().sizes()).c_str());
      }
      if (!theirs.is_floating_point()) {
        return Status::error(StatusCode::kInvalidFile,
                             "%s: key '%s' holds %s values, expected floating point", what,
                             key.c_str(), std::string(c10::toString(theirs.scalar_type())).c_str());
      }
      torch::Tensor target = item.value();
      target.copy_(theirs.to(target.scalar_type()));
      used.insert(key);
    }
    return Status::success();
  };
  T2MX_RETURN_IF_ERROR(copy_all(module->named_parameters(true)));
  T2MX_RETURN_IF_ERROR(copy_all(module->named_buffers(true)));
  for (const auto& entry : state) {
    if (used.count(entry.first) == 0 && !dropped(entry.first)) {
      return Status::error(StatusCode::kInvalidFile,
                           "%s: unexpected key '%s' (shape %s): no counterpart in the model", what,
                           entry.first.c_str(), shape_text(entry.second.sizes()).c_str());
    }
  }
  return Status::success();
}

bool ends_with(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

std::string shape_text(const torch::IntArrayRef& shape) {
  std::string text = "[";
  for (std::size_t i = 0; i < shape.size(); ++i) {
    text += (i == 0 ? "" : ", ") + std::to_string(shape[i]);
  }
  return text + "]";
}

Result<models::VqConfig> infer_vq_config(const StateDict& state, const models::VqConfig& base,
                                         const ArchitectureHints& hints) {
  const char* what = "VQ-VAE state dict";
  const TensorIndex index = index_of(state);
  models::VqConfig config = base;
  T2MX_ASSIGN_OR_RETURN(const torch::Tensor* first,
                        require(index, "vqvae.encoder.model.0.weight", 3, what));
  T2MX_ASSIGN_OR_RETURN(const torch::Tensor* codebook,
                        require(index, "vqvae.quantizer.codebook", 2, what));
  config.width = static_cast<int>(first->size(0));
  config.input_dim = static_cast<int>(first->size(1));
  config.codebook_size = static_cast<int>(codebook->size(0));
  config.code_dim = static_cast<int>(codebook->size(1));
  config.down_t = count_present(index, "vqvae.encoder.model.", 2, ".0.weight");
  if (config.down_t == 0) {
    return Status::error(StatusCode::kInvalidFile,
                         "%s: missing key 'vqvae.encoder.model.2.0.weight'"
                         " (no downsampling stage)",
                         what);
  }
  config.depth = count_present(index, "vqvae.encoder.model.2.1.model.", 0, ".conv1.weight");
  if (config.depth == 0) {
    return Status::error(StatusCode::kInvalidFile,
                         "%s: missing key 'vqvae.encoder.model.2.1.model.0.conv1.weight'", what);
  }
  config.dilation_growth = hints.vq_dilation_growth;
  config.padding = models::ConvPadding::kSymmetric;
  return config;
}

Result<models::GptConfig> infer_gpt_config(const StateDict& state, const models::GptConfig& base,
                                           const ArchitectureHints& hints) {
  const char* what = "GPT state dict";
  const TensorIndex index = index_of(state);
  models::GptConfig config = base;
  T2MX_ASSIGN_OR_RETURN(const torch::Tensor* tok_emb,
                        require(index, "trans_base.tok_emb.weight", 2, what));
  T2MX_ASSIGN_OR_RETURN(const torch::Tensor* cond_emb,
                        require(index, "trans_base.cond_emb.weight", 2, what));
  T2MX_ASSIGN_OR_RETURN(const torch::Tensor* positions,
                        require(index, "trans_base.pos_embed.embed", 3, what));
  config.codebook_size = static_cast<int>(tok_emb->size(0)) - 2;
  config.embed_dim = static_cast<int>(tok_emb->size(1));
  config.condition_dim = static_cast<int>(cond_emb->size(1));
  config.block_size = static_cast<int>(positions->size(0));
  config.base_layers = count_present(index, "trans_base.blocks.", 0, ".ln1.weight");
  config.branch_layers = count_present(index, "trans_head.blocks.", 0, ".ln1.weight");
  const std::string mlp_key = config.base_layers > 0 ? "trans_base.blocks.0.mlp.0.weight"
                                                     : "trans_head.blocks.0.mlp.0.weight";
  T2MX_ASSIGN_OR_RETURN(const torch::Tensor* mlp, require(index, mlp_key, 2, what));
  if (config.codebook_size < 1 || mlp->size(0) % config.embed_dim != 0) {
    return Status::error(StatusCode::kInvalidFile,
                         "%s: key '%s' has shape %s, not a multiple of embed_dim %d", what,
                         mlp_key.c_str(), shape_text(mlp->sizes()).c_str(), config.embed_dim);
  }
  config.ff_multiplier = static_cast<int>(mlp->size(0) / config.embed_dim);
  if (hints.gpt_heads < 1 || config.embed_dim % hints.gpt_heads != 0) {
    return Status::error(StatusCode::kInvalidArgument,
                         "heads %d does not divide the GPT's embed_dim %d (from "
                         "trans_base.tok_emb.weight)",
                         hints.gpt_heads, config.embed_dim);
  }
  config.heads = hints.gpt_heads;
  config.plain_token_embedding = true;
  config.hand_branch = false;
  config.face_branch = false;
  return config;
}

Status load_t2mgpt_vq(const StateDict& state, models::VqVaeImpl* vq, const char* what) {
  const std::set<std::string> derived = {"quantizer.code_sum", "quantizer.code_count",
                                         "quantizer.initialized"};
  T2MX_RETURN_IF_ERROR(copy_by_name(
      state, vq, kVqPrefix, derived, [](const std::string&) { return false; }, what));
  torch::NoGradGuard no_grad;
  vq->quantizer->code_sum.copy_(vq->quantizer->codebook);
  vq->quantizer->code_count.fill_(1.0);
  vq->quantizer->initialized.fill_(1.0);
  return Status::success();
}

Status load_t2mgpt_gpt(const StateDict& state, models::MultiIndexGptImpl* gpt, const char* what) {
  for (const auto& entry : state) {
    if (!ends_with(entry.first, ".attn.mask")) continue;
    const torch::Tensor& mask = entry.second;
    const int64_t n = mask.dim() == 4 ? mask.size(3) : -1;
    if (mask.dim() != 4 || mask.size(0) != 1 || mask.size(1) != 1 || mask.size(2) != n ||
        !torch::equal(mask.to(torch::kFloat32), torch::ones({1, 1, n, n}).tril())) {
      return Status::error(StatusCode::kInvalidFile,
                           "%s: key '%s' (shape %s) is not the causal mask tril(ones(1, 1, T, T))",
                           what, entry.first.c_str(), shape_text(mask.sizes()).c_str());
    }
  }
  auto dropped = [](const std::string& key) {
    return key == "trans_base.pos_embedding.weight" || ends_with(key, ".attn.mask");
  };
  return copy_by_name(state, gpt, "", {}, dropped, what);
}

}  // namespace t2mx::import_t2mgpt
