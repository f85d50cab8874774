// The GPT configuration the model tests share: 6 codes, two heads, one base and one branch
// layer, no dropout, so a forward pass takes microseconds and results are deterministic.
#pragma once

#include "training/models/model_config.h"

namespace t2mx::models {

inline GptConfig tiny_gpt() {
  GptConfig c;
  c.codebook_size = 6;
  c.code_dim = 4;
  c.condition_dim = 5;
  c.embed_dim = 16;
  c.heads = 2;
  c.base_layers = 1;
  c.branch_layers = 1;
  c.block_size = 10;
  c.dropout = 0.0f;
  return c;
}

}  // namespace t2mx::models
