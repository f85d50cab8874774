// The multi-indexing GPT stage (paper §3.2-3.3, eq. 4-7). At creation it loads the trained,
// frozen experts from RUN_DIR (vq_body.ckpt, and vq_hand / vq_face for the branches the config
// has) and tokenises every body-bearing sample of the train and val splits with them (whole
// motions, eval mode); hand / face tokens exist for the samples that carry those modalities
// (the masks of eq. 4). The text encoder comes from RUN_DIR/text.ckpt (the text stage), else
// from --clip TorchScript weights, else (trainable configs only) from its seeded initialisation;
// it trains jointly when config.text.trainable.
//
// A batch (the every-modality sampler: body, hand and face samples in each batch) takes, per
// sample, a random window of at most block_size targets of "codes, END" (all of it when short),
// inputs are the targets shifted right and corrupted (T2M-GPT's pkeep), and the loss is eq. (7):
// models::final_loss over the body, hand and face branches plus consistency.
//
// Checkpoint (stage "gpt"): modules "gpt", "text", "consistency" (when enabled); generators
// "crop"; note "sampler". Ownership: borrows the dataset; owns the models and token lists.
#pragma once

#include <memory>
#include <random>
#include <string>

#include "training/data/packed/packed_dataset.h"
#include "training/models/consistency.h"
#include "training/models/gpt.h"
#include "training/models/text_encoder.h"
#include "training/train/batch_sampler.h"
#include "training/train/caption_tokens.h"
#include "training/train/training_stage.h"

namespace t2mx::train {

struct GptStageOptions {
  const data::PackedDataset* dataset = nullptr;
  models::ModelConfig config;
  std::string run_dir;  // where the experts' (and the text stage's) checkpoints are
  std::string clip;     // optional TorchScript CLIP text weights
  std::uint64_t seed = 1;
  torch::Device device = torch::kCPU;
  int max_validation_batches = 4;
};

class GptStage : public TrainingStage {
 public:
  // Errors name the missing checkpoint ("train vq --modality hand first"), or the dataset lack.
  static Result<std::unique_ptr<GptStage>> create(const GptStageOptions& options);

  std::string name() const override { return "gpt"; }
  std::vector<std::string> loss_names() const override;
  std::vector<torch::Tensor> parameters() override;
  void set_training(bool training) override;
  LossTerms train_losses() override;
  LossTerms validation_losses() override;
  void add_checkpoint_parts(CheckpointParts* parts) override;
  void save_notes(std::map<std::string, std::string>* notes) const override;
  Status restore_notes(const std::map<std::string, std::string>& notes) override;

 private:
  struct Tokens {
    std::vector<std::int64_t> body, hand, face;  // codes (empty when the modality is absent)
  };
  GptStage(const GptStageOptions& options, CaptionTokens captions);
  LossTerms batch_losses(const std::vector<std::size_t>& samples, bool train);

  GptStageOptions options_;
  CaptionTokens captions_;
  models::MultiIndexGpt gpt_{nullptr};
  models::ClipTextEncoder text_{nullptr};
  models::ConsistencyExtractors extractors_{nullptr};
  std::map<std::size_t, Tokens> tokens_;
  std::unique_ptr<BatchSampler> sampler_;
  std::vector<std::size_t> validation_;
  std::mt19937_64 crop_;
};

}  // namespace t2mx::train
