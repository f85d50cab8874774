// FloatModel: a whole T2M-X model in float, in the schema's structure and PyTorch's layouts
// (Linear [out, in], Conv1d [out, in, kernel], tables [rows, width]), before quantization. The
// converter's checkpoint reader (converter/torch_import) fills one from a trained run; the
// example generator fills one with seeded random weights; build_model_file() quantizes, packs
// and checks it into the file's object tree. Plain data, no LibTorch; values are copied freely.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "schemas/t2mx_model_generated.h"

namespace t2mx::converter {

struct FloatLinear {
  std::uint32_t out = 0, in = 0;
  std::vector<float> weight;  // [out][in]
  std::vector<float> bias;    // [out], or empty for none
};

struct FloatConv1d {
  std::uint32_t out = 0, in = 0, kernel = 1, dilation = 1;
  std::vector<float> weight;  // [out][in][kernel]
  std::vector<float> bias;    // [out], or empty
};

struct FloatLayerNorm {
  std::vector<float> weight, bias;  // [dim] each
  float epsilon = 1e-5f;
};

// Pre-LN block: x += out(attn(query, key, value of ln1(x))); x += proj(act(fc(ln2(x)))).
struct FloatBlock {
  FloatLayerNorm ln1;
  FloatLinear query, key, value, out;
  FloatLayerNorm ln2;
  FloatLinear fc, proj;
};

struct FloatTextEncoder {
  std::uint32_t context_length = 77, width = 0, num_heads = 0, ff_dim = 0, embed_dim = 0;
  fb::Activation activation = fb::Activation::QUICK_GELU;
  // CLIP's byte-level BPE merges ("left right"), in rank order: the vocabulary follows from
  // them (512 byte symbols, the merges, <|startoftext|>, <|endoftext|>).
  std::vector<std::string> merges;
  std::vector<float> token_embedding;       // [vocab][width], vocab = 512 + merges + 2
  std::vector<float> positional_embedding;  // [context_length][width]
  std::vector<FloatBlock> blocks;
  FloatLayerNorm ln_final;
  FloatLinear projection;  // [embed_dim][width], no bias (CLIP's text_projection, transposed)

  std::uint32_t vocab_size() const { return 512 + static_cast<std::uint32_t>(merges.size()) + 2; }
};

struct FloatGptBranch {
  std::string name;  // "body", "hand", "face"
  fb::ModalityKind modality = fb::ModalityKind::BODY;
  std::vector<FloatBlock> blocks;
  FloatLayerNorm ln_f;
  FloatLinear head;  // [K + 1][E], no bias
};

struct FloatGpt {
  std::uint32_t embed_dim = 0, num_heads = 0, ff_dim = 0, block_size = 0;
  fb::Activation activation = fb::Activation::GELU;
  FloatLinear cond_projection;  // [E][text embed_dim]
  // Row t is the base's input for body token t, t in [0, K + 2): T2M-X's code_proj(codebook)
  // rows then END and PAD, folded by the reader; or T2M-GPT's tok_emb.
  std::vector<float> token_embedding;
  std::vector<FloatBlock> base_blocks;
  std::vector<FloatGptBranch> branches;
};

struct FloatUpStage {
  std::vector<FloatConv1d> conv1, conv2;  // one pair per residual block
  FloatConv1d conv;
};

struct FloatDecoder {
  std::uint32_t width = 0, down_t = 2, depth = 3;
  std::vector<std::uint32_t> dilations;  // of each residual block's conv1, in order
  fb::PaddingMode padding_mode = fb::PaddingMode::SYMMETRIC;
  std::uint32_t lookahead_frames = 0;  // CAUSAL only
  FloatConv1d conv_in;
  std::vector<FloatUpStage> stages;
  FloatConv1d conv_mid, conv_out;
};

struct FloatModality {
  fb::ModalityKind kind = fb::ModalityKind::BODY;
  fb::FeatureLayout feature_layout = fb::FeatureLayout::T2MX;
  std::uint32_t feature_dim = 0;
  std::vector<float> mean, std;  // [feature_dim]: feature = (raw - mean) / std
  std::uint32_t codebook_size = 0, code_dim = 0;
  std::vector<float> codebook;  // [codebook_size][code_dim]
  FloatDecoder decoder;
};

struct FloatSource {
  std::string role, path, sha256;  // as Provenance.sources
};

struct FloatModel {
  std::uint32_t fps = 30, downsampling = 4, max_tokens = 0;
  std::vector<float> canonical_rest_joints;  // 165 values, or empty when unknown
  FloatTextEncoder text;
  FloatGpt gpt;
  std::vector<FloatModality> modalities;
  // Provenance.
  std::string description;
  std::vector<FloatSource> sources;
  std::uint64_t seed = 0;
  bool random_weights = false;
};

// The feature segments of a layout (names, offsets, lengths) as the model file records them.
struct SegmentSpec {
  const char* name;
  std::uint32_t offset, length;
};
std::vector<SegmentSpec> feature_segments(fb::ModalityKind kind, fb::FeatureLayout layout);
// Its feature size: 260 / 180 / 56, 263 for HUMANML3D_263.
std::uint32_t feature_dim_of(fb::ModalityKind kind, fb::FeatureLayout layout);

}  // namespace t2mx::converter
