// Text -> motion on the host with the trained LibTorch models of a run: caption -> ClipTokenizer
// -> text encoder -> multi-indexing GPT, one step per token (sample_token_sequences: seeded
// greedy / categorical / top-k / temperature, END handling, the length-consistency rule) ->
// body / hand / face tokens -> each VQ expert's decoder -> de-normalised features (30 fps,
// 2^down_t frames per token).
//
// The GPT has no KV cache here: each step re-runs the whole prefix (at most block_size - 1
// tokens); captions are generated in batches instead (generate_motions), which is what the host
// evaluator can afford; the runtime has its own streaming path.
//
// Run folder (training/train): vq_<m>.ckpt (modules "vq_<m>", "norm_<m>"), gpt.ckpt (modules
// "gpt", "text"; its config text is the run's config). Ownership: TrainedModels owns its modules
// (LibTorch holders); everything returned is a fresh copy.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <torch/torch.h>

#include "runtime/core/result.h"
#include "runtime/text/clip_tokenizer.h"
#include "training/eval/generation_options.h"
#include "training/models/gpt.h"
#include "training/models/model_config.h"
#include "training/models/text_encoder.h"
#include "training/models/vq_vae.h"
#include "training/train/feature_normalizer.h"

namespace t2mx::eval {

struct TrainedModels {
  models::ModelConfig config;
  models::ClipTextEncoder text{nullptr};
  models::MultiIndexGpt gpt{nullptr};
  // Indexed by models::Modality; null (empty holder) when the run has no such expert.
  models::VqVae vq[3] = {models::VqVae{nullptr}, models::VqVae{nullptr}, models::VqVae{nullptr}};
  train::FeatureNormalizer norm[3] = {train::FeatureNormalizer{nullptr},
                                      train::FeatureNormalizer{nullptr},
                                      train::FeatureNormalizer{nullptr}};
};

// Loads gpt.ckpt and the experts of the branches its config has, all in eval mode. Errors name
// the missing or mismatched checkpoint. `feature_dims` are the packed dataset's body / hand /
// face row widths (the normalisers' sizes).
Result<TrainedModels> load_trained_models(const std::string& run_dir, const int feature_dims[3]);

struct GeneratedMotion {
  std::vector<std::int64_t> body_tokens, hand_tokens, face_tokens;
  int num_frames = 0;
  // num_frames x dim each, de-normalised; empty when the model has no such branch/expert.
  std::vector<float> body, hand, face;
};

// Generates one motion for `caption` (generate_motions of one). Errors: kInternal carrying a
// LibTorch exception's message.
Result<GeneratedMotion> generate_motion(TrainedModels& models, text::ClipTokenizer& tokenizer,
                                        std::string_view caption, const GenerationOptions& options);

// One motion per caption, caption i drawn with options[i] (its own seed, sampler and length):
// the text encoder runs once over the batch and every GPT step is one forward over the motions
// still running (they all have as many tokens), so a batch costs about what its longest motion
// does. Each motion is what generate_motion gives alone up to the batched arithmetic's rounding.
// Errors: kInvalidArgument when the lists differ in length or are empty; kInternal as above.
Result<std::vector<GeneratedMotion>> generate_motions(
    TrainedModels& models, text::ClipTokenizer& tokenizer,
    const std::vector<std::string_view>& captions, const std::vector<GenerationOptions>& options);

}  // namespace t2mx::eval
