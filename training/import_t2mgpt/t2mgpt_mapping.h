// T2M-GPT's state dicts → our modules (training/models): dimensions read from the shapes,
// every key mapped by name, every shape checked, missing and unexpected keys named.
//
// Mapping table (T2M-GPT key → our parameter or buffer):
//   vqvae.<name>                      → VqVae <name>, 1:1 (encoder.model.*, decoder.model.*,
//                                       quantizer.codebook); our extra EMA buffers are set to a
//                                       converged state: quantizer.code_sum = codebook,
//                                       quantizer.code_count = 1, quantizer.initialized = 1
//   trans_base.* / trans_head.*       → MultiIndexGpt (plain token embedding, body branch only)
//                                       with the same names, 1:1
//   trans_base.pos_embedding.weight   → dropped (unused by T2M-GPT's forward)
//   trans_{base,head}.blocks.<i>.attn.mask → dropped after checking it is the causal mask
//                                       (ours is built on the fly)
// Dimensions from shapes: VQ input_dim, width (encoder.model.0.weight), codebook size and
// code_dim (quantizer.codebook), down_t (encoder stages present), depth (residual blocks of
// stage 2); GPT codebook size and embed_dim (tok_emb.weight), condition_dim (cond_emb.weight),
// block_size (pos_embed.embed), ff multiplier (blocks.0.mlp.0.weight), layer counts (blocks
// present). Not recorded by any shape, so given as hints: the GPT's head count and the VQ's
// dilation growth (T2M-GPT's released models: 16 and 3).
//
// Tensors saved as float16/bfloat16/float64 are converted to float32 (exactly for the first two).
#pragma once

#include "runtime/core/result.h"
#include "training/import_t2mgpt/torch_state_dict.h"
#include "training/models/gpt.h"
#include "training/models/model_config.h"
#include "training/models/vq_vae.h"

namespace t2mx::import_t2mgpt {

struct ArchitectureHints {
  int gpt_heads = 16;
  int vq_dilation_growth = 3;
};

// `base` supplies every field the shapes do not determine. Errors (kInvalidFile): a key the
// inference needs is missing or has the wrong rank (naming it), inconsistent sizes.
Result<models::VqConfig> infer_vq_config(const StateDict& state, const models::VqConfig& base,
                                         const ArchitectureHints& hints);
Result<models::GptConfig> infer_gpt_config(const StateDict& state, const models::GptConfig& base,
                                           const ArchitectureHints& hints);

// Copies T2M-GPT's tensors into `vq` / `gpt` (built from the inferred config). Errors
// (kInvalidFile) name the T2M-GPT key: missing, mis-shaped (with both shapes), non-floating,
// unexpected, or a non-causal attention mask. `what` names the file in messages.
Status load_t2mgpt_vq(const StateDict& state, models::VqVaeImpl* vq, const char* what);
Status load_t2mgpt_gpt(const StateDict& state, models::MultiIndexGptImpl* gpt, const char* what);

// "[512, 263, 3]" for messages.
std::string shape_text(const torch::IntArrayRef& shape);

}  // namespace t2mx::import_t2mgpt
