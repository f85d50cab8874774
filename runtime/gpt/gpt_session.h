// GptSession: one generation's state on the device: the text condition, the KV caches of every
// transformer layer for the model's longest motion, and the activations of the text encoder and
// of one GPT step, all in one arena planned by the GptModel (nothing is allocated after
// create()). begin() encodes a sentence; each step() runs one position of the base and every
// branch and gives their logits; the caller (token_generator.h) samples and feeds the body
// token back.
//
// Ownership: a session borrows its GptModel (which must outlive it) and, when given one, the
// caller's buffer and thread pool. One session is used by one thread at a time; any number of
// sessions may share a GptModel across threads. Results do not depend on the pool's size: every
// output is computed by one thread in one order (float_kernels_impl.h, the int8 kernels).
#pragma once

#include <cstddef>
#include <optional>
#include <string_view>

#include "platform/thread_pool.h"
#include "runtime/arena/arena.h"
#include "runtime/core/result.h"
#include "runtime/gpt/gpt_model.h"
#include "runtime/text/encode_workspace.h"

namespace t2mx::gpt {

// What tokenizing the text found (none of it is an error).
struct TextEncoding {
  int tokens = 0;                 // ids between <|startoftext|> and <|endoftext|>
  bool truncated = false;         // more than the context holds: the first ones were kept
  bool input_truncated = false;   // longer than GptModel::kMaxTextBytes: cut at a character
  int invalid_utf8_replaced = 0;  // ill-formed UTF-8 read as U+FFFD
};

// One step's logits, one array of logits_count() floats per branch in the model's branch order
// (views into the session's arena, valid until its next step or begin).
struct StepLogits {
  const float* branch[8] = {};
  int branches = 0;
  int count = 0;
};

// Sees every dense layer the session runs: its fp32 input rows and its output, right after the
// layer ran (for the converter's per-layer accuracy report). Called on the session's thread.
class LayerObserver {
 public:
  virtual ~LayerObserver() = default;
  virtual void on_layer(const DenseLayer& layer, const float* x, int rows, const float* y) = 0;
};

class GptSession {
 public:
  // Bytes (and base alignment) of the buffer a session needs.
  static std::size_t required_bytes(const GptModel& model);
  static std::size_t required_alignment(const GptModel& model);

  // In the caller's buffer (at least required_bytes, aligned to required_alignment), or with
  // exactly one allocation. `pool` may be null (the calling thread does everything).
  static Result<GptSession> create(const GptModel& model, void* buffer, std::size_t bytes,
                                   platform::ThreadPool* pool);
  static Result<GptSession> create(const GptModel& model, platform::ThreadPool* pool);

  GptSession(GptSession&&) noexcept = default;
  GptSession& operator=(GptSession&&) noexcept = default;

  // Tokenizes `text` (any UTF-8), encodes it into the condition and empties the caches.
  // Errors: kInvalidArgument for a text with nothing to tokenize (empty or white space).
  Status begin(std::string_view text, TextEncoding* info);

  // Runs the next position and fills `logits`: `input_token` is -1 for the first step (the
  // condition's position) and afterwards the previous body token, a code in [0, K).
  // Errors: kFailedPrecondition before begin(), kOutOfRange when the model's longest motion
  // is reached, kInvalidArgument for a bad token.
  Status step(int input_token, StepLogits* logits);

  // Positions run since begin() (0: none; the next step's position).
  int position() const { return position_; }
  // The text condition of the last begin() (text embed_dim floats).
  const float* condition() const { return condition_; }
  // The sampler's scratch in this arena (TokenSampler::scratch_bytes(logits_count())).
  void* sampler_scratch() const { return sampler_scratch_; }
  const GptModel& model() const { return *model_; }
  std::size_t arena_bytes() const { return arena_.capacity(); }

  // Null (the default) or an observer of every dense layer from now on; not owned. With none,
  // a step pays one test per batch of products.
  void set_layer_observer(LayerObserver* observer) { observer_ = observer; }

 private:
  GptSession() = default;
  static Result<GptSession> bind(const GptModel& model, arena::Arena arena,
                                 platform::ThreadPool* pool);

  struct Slot {  // one branch's (or the base's) step activations
    float *x, *h, *q, *kv, *a, *m, *scales, *scores;
    std::int8_t* q8;
  };
  // One block to run at this position: its weights, its KV cache layer, its activations.
  struct Lane {
    const BlockLayers* block;
    int layer;
    Slot slot;
  };
  static constexpr int kMaxLanes = 8;  // branches (StepLogits::branch)
  void encode_text(int rows);
  void blocks_step(const Lane* lanes, int count);
  // The session's ways of running layers (each tells the observer, if any).
  void run_batch(const Product* batch, int n, int rows);
  void run_layer(const DenseLayer& layer, const float* x, int rows, QuantizedRows scratch,
                 float* y);
  void add_qkv(const BlockLayers& b, const float* h, int rows, QuantizedRows scratch, float* q,
               float* k, float* v, Product* batch, int* n);
  void layer_norm(const LayerNormParams& ln, const float* x, int rows, int cols, float* y) const;
  void activate(float* x, int count) const;
  Slot slot(int i) const;

  const GptModel* model_ = nullptr;
  platform::ThreadPool* pool_ = nullptr;
  LayerObserver* observer_ = nullptr;
  arena::Arena arena_;
  std::optional<text::EncodeWorkspace> workspace_;
  int position_ = 0;
  bool begun_ = false;
  text::ClipContext context_;
  float *k_cache_ = nullptr, *v_cache_ = nullptr, *condition_ = nullptr, *logits_ = nullptr;
  void* sampler_scratch_ = nullptr;
  // Text encoder activations.
  float *tx_ = nullptr, *th_ = nullptr, *tq_ = nullptr, *tk_ = nullptr, *tv_ = nullptr,
        *ta_ = nullptr, *tm_ = nullptr, *tscales_ = nullptr, *tscores_ = nullptr;
  std::int8_t* tq8_ = nullptr;
  // Step activations, slots side by side.
  float *sx_ = nullptr, *sh_ = nullptr, *sq_ = nullptr, *skv_ = nullptr, *sa_ = nullptr,
        *sm_ = nullptr, *sscales_ = nullptr, *sscores_ = nullptr;
  std::int8_t* sq8_ = nullptr;
  std::size_t q8_slot_bytes_ = 0;
};

}  // namespace t2mx::gpt
