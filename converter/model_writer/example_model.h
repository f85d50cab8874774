// A complete, valid model with seeded random weights: every module of the schema (text
// encoder with a BPE tokenizer, GPT base + body/hand/face branches, three VQ decoders and
// codebooks, feature layouts and statistics), for `t2mx-convert example`, the quick start, the
// tests and the performance work. Its provenance says it is random and not trained. Built as a
// FloatModel and written by the same builder as converted models (model_file_builder.h), so it
// holds exactly what a converted file holds.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "converter/model_writer/float_model.h"
#include "runtime/core/result.h"
#include "schemas/t2mx_model_generated.h"

namespace t2mx::converter {

struct ExampleConfig {
  std::string name;
  std::uint32_t text_width, text_layers, text_heads, text_embed_dim;
  // Merges learned on a small built-in corpus; 0 = CLIP's real 48,894 merges from
  // `clip_merges_path` (vocabulary 49,408, as CLIP ViT-B/32's text tower).
  std::uint32_t text_merges;
  std::string clip_merges_path;
  std::uint32_t gpt_embed_dim, gpt_heads, gpt_base_layers, gpt_branch_layers;
  std::uint32_t codebook_size, code_dim, decoder_width, down_t, depth;
  std::uint32_t max_tokens;
};

// "tiny" (a few hundred KB, fast under QEMU and sanitizers), "small" (a few MB, the paper's
// codebook size 512) or "paper" (the paper's sizes: GPT 9 base + 3 x 9 branch blocks, width 512,
// 16 heads, codebooks 512 x 512, about 114.5 M GPT weights; a CLIP ViT-B/32-size text tower,
// width 512, 12 layers, CLIP's BPE). Throws std::invalid_argument for any other name.
ExampleConfig example_config(const std::string& name);

// The random model in float. Deterministic in (config, seed). Errors: the CLIP merge file of
// "paper" missing or unreadable.
Result<FloatModel> make_example_float_model(const ExampleConfig& config, std::uint64_t seed);

// The same, built into the file's tree (int8, packed). Deterministic: the same arguments give
// byte-identical files. Throws std::runtime_error if the model cannot be made.
std::unique_ptr<fb::ModelT> make_example_model(const ExampleConfig& config, std::uint64_t seed);

}  // namespace t2mx::converter
