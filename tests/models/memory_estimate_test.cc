// The memory estimate counts parameters from the config alone: the counts must be the modules'
// own, for every variant a config can build (paper input or T2M-GPT's token table, one or
// three branches, one or two GRU directions, CLIP or small text encoders).
#include <gtest/gtest.h>

#include <torch/torch.h>

#include "training/models/consistency.h"
#include "training/models/gpt.h"
#include "training/models/memory_estimate.h"
#include "training/models/text_encoder.h"
#include "training/models/vq_vae.h"

namespace t2mx::models {
namespace {

std::uint64_t numel(const std::vector<torch::Tensor>& parameters, bool trainable_only) {
  std::uint64_t n = 0;
  for (const torch::Tensor& p : parameters) {
    if (!trainable_only || p.requires_grad()) n += static_cast<std::uint64_t>(p.numel());
  }
  return n;
}

ModelConfig variant(bool bidirectional, bool plain_tokens, bool face_branch) {
  ModelConfig c = small_config();
  c.body.depth = 3;
  c.hand.width = 48;
  c.consistency.bidirectional = bidirectional;
  c.gpt.plain_token_embedding = plain_tokens;
  c.gpt.face_branch = face_branch;
  c.gpt.ff_multiplier = 3;
  c.text.vocab_size = 1000;  // keeps the test fast; the formula scales with it
  return c;
}

TEST(MemoryEstimate, ParameterCountsAreTheBuiltModulesCounts) {
  for (const ModelConfig& c :
       {small_config(), variant(true, true, false), variant(false, false, true)}) {
    SCOPED_TRACE(std::string(c.consistency.bidirectional ? "bidirectional" : "forward") +
                 (c.gpt.plain_token_embedding ? ", token table" : ", codebook input") +
                 (c.gpt.face_branch ? ", face branch" : ", no face branch"));
    for (const VqConfig* v : {&c.body, &c.hand, &c.face}) {
      EXPECT_EQ(numel(VqVae(*v)->parameters(), false), vq_parameter_count(*v));
    }
    EXPECT_EQ(numel(ClipTextEncoder(c.text)->parameters(), false),
              text_encoder_parameter_count(c.text));
    EXPECT_EQ(numel(MultiIndexGpt(c.gpt)->parameters(), true), gpt_parameter_count(c.gpt));
    EXPECT_EQ(numel(ConsistencyExtractors(c.gpt.codebook_size, c.consistency)->parameters(), false),
              consistency_parameter_count(c.gpt.codebook_size, c.consistency));
  }
}

}  // namespace
}  // namespace t2mx::models
