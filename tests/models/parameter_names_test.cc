// The humanml3d configuration's parameter names and shapes equal T2M-GPT's released state dict
// (REFERENCE.md) minus the `vqvae.` / `trans.` prefixes, so an importer maps keys 1:1. The GPT is
// built with 1 + 1 layers (full widths) to keep the test small; block keys repeat per layer.
#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

#include <torch/torch.h>

#include "training/models/gpt.h"
#include "training/models/vq_vae.h"

namespace t2mx::models {
namespace {

using Shapes = std::map<std::string, std::vector<int64_t>>;

Shapes shapes_of(torch::nn::Module& module, bool with_buffers) {
  Shapes out;
  for (const auto& p : module.named_parameters(true)) out[p.key()] = p.value().sizes().vec();
  if (with_buffers) {
    for (const auto& b : module.named_buffers(true)) out[b.key()] = b.value().sizes().vec();
  }
  return out;
}

// T2M-GPT's VQ-VAE keys for D = 263, width 512 (REFERENCE.md).
Shapes t2m_gpt_vqvae_keys() {
  Shapes k;
  auto conv = [&](const std::string& name, int64_t out, int64_t in, int64_t kernel) {
    k[name + ".weight"] = {out, in, kernel};
    k[name + ".bias"] = {out};
  };
  auto resnet = [&](const std::string& name) {
    for (int i = 0; i < 3; ++i) {
      conv(name + ".model." + std::to_string(i) + ".conv1", 512, 512, 3);
      conv(name + ".model." + std::to_string(i) + ".conv2", 512, 512, 1);
    }
  };
  conv("encoder.model.0", 512, 263, 3);
  for (int s : {2, 3}) {
    conv("encoder.model." + std::to_string(s) + ".0", 512, 512, 4);
    resnet("encoder.model." + std::to_string(s) + ".1");
  }
  conv("encoder.model.4", 512, 512, 3);
  conv("decoder.model.0", 512, 512, 3);
  for (int s : {2, 3}) {
    resnet("decoder.model." + std::to_string(s) + ".0");
    conv("decoder.model." + std::to_string(s) + ".2", 512, 512, 3);
  }
  conv("decoder.model.4", 512, 512, 3);
  conv("decoder.model.6", 263, 512, 3);
  k["quantizer.codebook"] = {512, 512};
  return k;
}

// T2M-GPT's transformer keys for E = 1024, K = 512, block 51, with `layers` blocks each.
Shapes t2m_gpt_transformer_keys(int layers) {
  Shapes k;
  const int64_t e = 1024;
  auto linear = [&](const std::string& name, int64_t out, int64_t in) {
    k[name + ".weight"] = {out, in};
    k[name + ".bias"] = {out};
  };
  auto blocks = [&](const std::string& owner) {
    for (int i = 0; i < layers; ++i) {
      const std::string b = owner + ".blocks." + std::to_string(i);
      k[b + ".ln1.weight"] = k[b + ".ln1.bias"] = k[b + ".ln2.weight"] = k[b + ".ln2.bias"] = {e};
      for (const char* n : {"key", "query", "value", "proj"}) linear(b + ".attn." + n, e, e);
      linear(b + ".mlp.0", 4 * e, e);
      linear(b + ".mlp.2", e, 4 * e);
    }
  };
  k["trans_base.tok_emb.weight"] = {514, e};
  linear("trans_base.cond_emb", e, 512);
  k["trans_base.pos_embed.embed"] = {51, 1, e};
  blocks("trans_base");
  blocks("trans_head");
  k["trans_head.ln_f.weight"] = k["trans_head.ln_f.bias"] = {e};
  k["trans_head.head.weight"] = {513, e};
  return k;
}

TEST(ParameterNames, HumanMl3dVqVaeMatchesT2mGptKeysAndShapes) {
  const ModelConfig config = humanml3d_config();
  VqVae vq(config.body);
  Shapes ours = shapes_of(*vq, /*with_buffers=*/true);
  // Our extra EMA state (documented in vq_vae.h); T2M-GPT does not save it.
  for (const char* extra :
       {"quantizer.code_sum", "quantizer.code_count", "quantizer.initialized"}) {
    EXPECT_EQ(ours.erase(extra), 1u) << extra;
  }
  EXPECT_EQ(ours, t2m_gpt_vqvae_keys());
}

TEST(ParameterNames, HumanMl3dGptMatchesT2mGptKeysAndShapes) {
  ModelConfig config = humanml3d_config();
  EXPECT_EQ(config.gpt.base_layers, 9);
  EXPECT_EQ(config.gpt.branch_layers, 9);
  config.gpt.base_layers = 1;
  config.gpt.branch_layers = 1;
  MultiIndexGpt gpt(config.gpt);
  EXPECT_EQ(shapes_of(*gpt, /*with_buffers=*/true), t2m_gpt_transformer_keys(1));
}

TEST(ParameterNames, PaperGptAddsBranchesAndTheCodebookInput) {
  GptConfig c = paper_config().gpt;
  c.base_layers = c.branch_layers = 1;
  c.embed_dim = 64;  // names do not depend on widths
  c.heads = 4;
  MultiIndexGpt gpt(c);
  const Shapes ours = shapes_of(*gpt, true);
  for (const char* key :
       {"trans_base.code_proj.weight", "trans_base.special_emb", "trans_base.body_codebook",
        "trans_head_hand.head.weight", "trans_head_face.ln_f.weight",
        "trans_head_face.blocks.0.attn.key.weight"}) {
    EXPECT_EQ(ours.count(key), 1u) << key;
  }
  EXPECT_EQ(ours.count("trans_base.tok_emb.weight"), 0u);
  EXPECT_EQ(ours.at("trans_base.body_codebook"), (std::vector<int64_t>{512, 512}));
}

}  // namespace
}  // namespace t2mx::models
