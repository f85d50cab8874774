// A complete, valid model with seeded random weights: every module of the schema (text
// encoder with a small learned BPE tokenizer, GPT base + body/hand/face branches, three VQ
// decoders and codebooks, feature layouts and statistics), for `t2mx-convert example`, the
// quick start and the tests. Its provenance says it is random and not trained.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "schemas/t2mx_model_generated.h"

namespace t2mx::converter {

struct ExampleConfig {
  std::string name;
  std::uint32_t text_width, text_layers, text_heads, text_embed_dim, text_merges;
  std::uint32_t gpt_embed_dim, gpt_heads, gpt_base_layers, gpt_branch_layers;
  std::uint32_t codebook_size, code_dim, decoder_width, down_t, depth;
  std::uint32_t max_tokens;
};

// "tiny" (a few hundred KB, fast under QEMU and sanitizers) or "small" (a few MB, the
// paper's codebook size 512). Throws std::invalid_argument for any other name.
ExampleConfig example_config(const std::string& name);

// Deterministic in (config, seed): the same arguments give byte-identical files.
std::unique_ptr<fb::ModelT> make_example_model(const ExampleConfig& config, std::uint64_t seed);

// CLIP's byte-to-symbol table (bytes_to_unicode), as UTF-8 strings in CLIP's vocabulary order:
// entry i is vocab[i] of a CLIP tokenizer.
std::string clip_byte_symbol(std::uint32_t index);

}  // namespace t2mx::converter
