// GptModel: the text encoder and multi-indexing GPT of a loaded .t2mx, prepared once for the
// device: every Linear a DenseLayer (int8 weights used in place from the mapped file), tables
// and norms as views into the file, the CLIP tokenizer built from the file's merges, the
// sinusoidal position table computed (exact_math.h: the same bits on every CPU), and the arena
// layout one session needs. Preparing allocates; afterwards everything is read-only, so one
// GptModel serves any number of sessions on any threads.
//
// Ownership: a GptModel borrows the model::Model it was prepared from (its bytes hold the
// weights), which must outlive it.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "runtime/arena/arena_layout.h"
#include "runtime/core/result.h"
#include "runtime/gpt/dense_layer.h"
#include "runtime/model/model.h"
#include "runtime/text/clip_tokenizer.h"

namespace t2mx::gpt {

struct LayerNormParams {
  const float* gamma = nullptr;
  const float* beta = nullptr;
  float eps = 1e-5f;
};

// Pre-LN block: x += out(attention(query, key, value of ln1(x))); x += proj(act(fc(ln2(x)))).
struct BlockLayers {
  LayerNormParams ln1, ln2;
  DenseLayer query, key, value, out, fc, proj;
};

// A lookup table of the file ([rows][width]; int8 with one scale per row, fp16 or fp32).
struct EmbeddingTable {
  fb::DType dtype = fb::DType::FP32;
  const void* data = nullptr;
  const float* row_scales = nullptr;
  int rows = 0, width = 0;
  // out [width] = row `id` (id in [0, rows), checked by the caller).
  void row(int id, float* out) const;
};

struct TextEncoderLayers {
  int vocab = 0, context = 0, width = 0, heads = 0, ff = 0, embed_dim = 0;
  EmbeddingTable tokens;     // [vocab][width]
  EmbeddingTable positions;  // [context][width]
  std::vector<BlockLayers> blocks;
  LayerNormParams ln_final;
  DenseLayer projection;  // [embed_dim][width]
};

struct BranchLayers {
  std::string name;
  fb::ModalityKind modality = fb::ModalityKind::BODY;
  std::vector<BlockLayers> blocks;
  LayerNormParams ln_f;
  DenseLayer head;  // [K + 1][E]
};

// The buffers of one session in the model's arena layout (offsets are the layout's).
struct SessionBuffers {
  arena::BufferId k_cache = 0, v_cache = 0;  // every layer's caches, layer after layer
  arena::BufferId condition = 0, logits = 0, sampler = 0, tokenizer = 0;
  // The text encoder's activations ([context] rows) and one step's (per branch, so branches
  // can run side by side), sharing memory.
  arena::BufferId text_x = 0, text_h = 0, text_q = 0, text_k = 0, text_v = 0, text_a = 0,
                  text_m = 0, text_q8 = 0, text_scales = 0, text_scores = 0;
  arena::BufferId step_x = 0, step_h = 0, step_q = 0, step_kv = 0, step_a = 0, step_m = 0,
                  step_q8 = 0, step_scales = 0, step_scores = 0;
};

class GptModel {
 public:
  // Errors: kFailedPrecondition for a model this runtime does not run (an int8 output
  // quantization), kInvalidFile if the tokenizer cannot be built from the file's merges.
  static Result<std::unique_ptr<GptModel>> prepare(const model::Model& model);

  GptModel(const GptModel&) = delete;
  GptModel& operator=(const GptModel&) = delete;

  const model::Model& model() const { return *model_; }
  const text::ClipTokenizer& tokenizer() const { return *tokenizer_; }
  const TextEncoderLayers& text() const { return text_; }

  int embed_dim() const { return embed_dim_; }
  int heads() const { return heads_; }
  int ff_dim() const { return ff_dim_; }
  int positions() const { return block_size_; }  // condition + at most max_tokens tokens
  int max_tokens() const { return max_tokens_; }
  int codebook_size() const { return codebook_size_; }  // K: END = K, PAD = K + 1
  int end_token() const { return codebook_size_; }
  int logits_count() const { return codebook_size_ + 1; }
  fb::Activation activation() const { return activation_; }

  const DenseLayer& cond_projection() const { return cond_projection_; }
  const EmbeddingTable& token_table() const { return token_table_; }      // [K + 2][E]
  const float* position_table() const { return position_table_.data(); }  // [positions][E]
  const std::vector<BlockLayers>& base_blocks() const { return base_blocks_; }
  const std::vector<BranchLayers>& branches() const { return branches_; }
  // Index of the branch of `modality`, or -1.
  int branch_index(fb::ModalityKind modality) const;

  // Transformer layers with a KV cache (base blocks, then each branch's), and one layer's
  // cache floats (k or v).
  int cache_layers() const { return cache_layers_; }
  std::size_t cache_floats_per_layer() const;

  const arena::ArenaLayout& layout() const { return layout_; }
  const SessionBuffers& buffers() const { return buffers_; }
  // Bytes of the KV caches of one session.
  std::size_t kv_cache_bytes() const;
  // The tokenizer workspace's input limit (longer texts are cut and flagged).
  static constexpr int kMaxTextBytes = 4096;

 private:
  GptModel() = default;
  Status plan_session();

  const model::Model* model_ = nullptr;
  std::optional<text::ClipTokenizer> tokenizer_;
  TextEncoderLayers text_;
  int embed_dim_ = 0, heads_ = 0, ff_dim_ = 0, block_size_ = 0, max_tokens_ = 0;
  int codebook_size_ = 0, cache_layers_ = 0;
  fb::Activation activation_ = fb::Activation::GELU;
  DenseLayer cond_projection_;
  EmbeddingTable token_table_;
  std::vector<float> position_table_;
  std::vector<BlockLayers> base_blocks_;
  std::vector<BranchLayers> branches_;
  arena::ArenaLayout layout_;
  SessionBuffers buffers_;
};

// T2M-GPT's fixed sinusoidal table (PE1d_sincos): out[p][2i] = sin(p w_i), out[p][2i + 1] =
// cos(p w_i), w_i = exp(-2i ln(10000) / E), in double with exact_math.h, rounded to float.
void sinusoidal_positions(int positions, int embed_dim, float* out);

}  // namespace t2mx::gpt
