// The multi-indexing GPT stage (paper §3.2-3.3, eq. 4-7). At creation it loads the trained,
// frozen experts from RUN_DIR (vq_body.ckpt, and vq_hand / vq_face for the branches the config
// has) and tokenises every body-bearing sample of the train and val splits with them (whole
// motions, eval mode); hand / face tokens exist for the samples that carry those modalities
// (the masks of eq. 4). The text encoder comes from RUN_DIR/text.ckpt (the text stage), else
// from --clip TorchScript weights, else (trainable configs only) from its seeded initialisation;
// it trains jointly when config.text.trainable.
//
// A batch (the every-modality sampler: body, hand and face samples in each batch) takes, per
// sample, the targets "codes, END" from the motion's first token, at most block_size of them
// (window_targets): position 0, the condition, always predicts the first token, as it does when
// generation starts from the text alone. A motion longer than block_size - 1 tokens is trained
// on its first block_size targets without its END (T2M-GPT and the paper cap tokens the same
// way); long_train_motions() counts them, so a config whose block is too short for its data is
// visible. Inputs are the targets shifted right and corrupted (T2M-GPT's pkeep), and the loss is
// eq. (7): models::final_loss over the body, hand and face branches plus consistency.
//
// Data-parallel (world_size > 1): every rank draws the same global batch, caption choices,
// targets (padded to the global batch's longest) and token corruption; it runs the text
// encoder and the GPT on its rows only, with dropout masks drawn for the global batch
// (models::RowDropout); the logits are gathered (global_batch.h) and every rank evaluates the
// loss of the whole batch, so the ranks train what one process with the whole batch would.
// Validation runs whole on every rank.
//
// Checkpoint (stage "gpt"): modules "gpt", "text", "consistency" (when enabled); generator
// "crop" (caption choices; the name is kept from when it also drew crops); note "sampler".
// Ownership: borrows the dataset; owns the models and token lists.
#pragma once

#include <memory>
#include <random>
#include <string>

#include "training/data/packed/packed_dataset.h"
#include "training/models/batch_collective.h"
#include "training/models/consistency.h"
#include "training/models/gpt.h"
#include "training/models/text_encoder.h"
#include "training/train/batch_sampler.h"
#include "training/train/caption_tokens.h"
#include "training/train/training_stage.h"

namespace t2mx::train {

// How many targets a motion of `codes` tokens trains on: its codes and END, cut at block_size.
std::size_t window_targets(std::size_t codes, int block_size);

struct GptStageOptions {
  const data::PackedDataset* dataset = nullptr;
  models::ModelConfig config;
  std::string run_dir;  // where the experts' (and the text stage's) checkpoints are
  std::string clip;     // optional TorchScript CLIP text weights
  std::uint64_t seed = 1;
  torch::Device device = torch::kCPU;
  int max_validation_batches = 4;
  // Data-parallel (world_size > 1; the collective is then required): see the header comment.
  int rank = 0;
  int world_size = 1;
  const models::BatchCollective* collective = nullptr;
};

class GptStage : public TrainingStage {
 public:
  // Errors name the missing checkpoint ("train vq --modality hand first"), or the dataset lack.
  static Result<std::unique_ptr<GptStage>> create(const GptStageOptions& options);

  std::string name() const override { return "gpt"; }
  std::vector<std::string> loss_names() const override;
  std::vector<std::string> loss_units() const override;
  std::vector<torch::Tensor> parameters() override;
  void set_training(bool training) override;
  LossTerms train_losses() override;
  LossTerms validation_losses() override;
  void add_checkpoint_parts(CheckpointParts* parts) override;
  void save_notes(std::map<std::string, std::string>* notes) const override;
  Status restore_notes(const std::map<std::string, std::string>& notes) override;

  // The targets of a batch of `samples` (dataset indices of tokenised samples): per sample
  // window_targets(...) targets from its first token, then PAD; hand/face masks.
  models::GptTargets batch_targets(const std::vector<std::size_t>& samples) const;
  // The frozen body expert's tokens of a tokenised sample (train or val split).
  const std::vector<std::int64_t>& body_tokens(std::size_t sample) const;
  const std::vector<std::size_t>& validation_samples() const { return validation_; }
  // Train motions with more than block_size - 1 tokens (trained on a prefix, without END).
  std::size_t long_train_motions() const { return long_train_motions_; }
  std::size_t train_motions() const { return sampler_->pool_size(); }

 private:
  struct Tokens {
    std::vector<std::int64_t> body, hand, face;  // codes (empty when the modality is absent)
  };
  GptStage(const GptStageOptions& options, CaptionTokens captions);
  LossTerms batch_losses(const std::vector<std::size_t>& samples, bool train);
  // consistency.pretrain_steps: the extractors alone on ground-truth token triples.
  Status pretrain_consistency(const std::vector<std::size_t>& train);

  GptStageOptions options_;
  CaptionTokens captions_;
  models::MultiIndexGpt gpt_{nullptr};
  models::ClipTextEncoder text_{nullptr};
  models::ConsistencyExtractors extractors_{nullptr};
  std::map<std::size_t, Tokens> tokens_;
  std::unique_ptr<BatchSampler> sampler_;
  std::vector<std::size_t> validation_;
  std::mt19937_64 crop_;    // caption choice (the checkpoint's generator "crop")
  models::BatchRows rows_;  // this rank's rows of the current batch (the GPT's dropout reads it)
  std::size_t long_train_motions_ = 0;
};

}  // namespace t2mx::train
