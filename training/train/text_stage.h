// The text-encoder stage (configs whose text encoder trains, e.g. `small`: no CLIP weights are
// bundled): CLIP-style contrastive alignment of the text feature with a motion feature, the
// time-mean of the frozen body expert's encoder latents (RUN_DIR/vq_body.ckpt) through a learned
// linear projection ("text_motion_projection"), with the symmetric InfoNCE of
// models::symmetric_info_nce (temperature config.consistency.temperature) over the batch.
// Batches: random crops of optim.window_frames frames of body-bearing train samples and one of
// their captions at random. The GPT stage then starts from this encoder.
//
// Data-parallel (world_size > 1): every rank draws the global batch's crops and captions,
// encodes its rows, and gathers both embeddings (global_batch.h) for the InfoNCE over the whole
// batch.
//
// Checkpoint (stage "text"): modules "text", "text_motion_projection"; generator "crop"; note
// "sampler". Ownership: borrows the dataset.
#pragma once

#include <memory>
#include <random>

#include "training/data/packed/packed_dataset.h"
#include "training/models/batch_collective.h"
#include "training/models/text_encoder.h"
#include "training/models/vq_vae.h"
#include "training/train/batch_sampler.h"
#include "training/train/caption_tokens.h"
#include "training/train/feature_normalizer.h"
#include "training/train/training_stage.h"

namespace t2mx::train {

struct TextStageOptions {
  const data::PackedDataset* dataset = nullptr;
  models::ModelConfig config;
  std::string run_dir;
  std::uint64_t seed = 1;
  torch::Device device = torch::kCPU;
  int rank = 0;
  int world_size = 1;
  const models::BatchCollective* collective = nullptr;  // required when world_size > 1
};

class TextStage : public TrainingStage {
 public:
  // Errors: a frozen text config, a missing vq_body.ckpt, no captioned body sample.
  static Result<std::unique_ptr<TextStage>> create(const TextStageOptions& options);

  std::string name() const override { return "text"; }
  std::vector<std::string> loss_names() const override { return {"loss"}; }
  std::vector<std::string> loss_units() const override { return {"nats"}; }  // InfoNCE
  std::vector<torch::Tensor> parameters() override;
  void set_training(bool training) override;
  LossTerms train_losses() override;
  LossTerms validation_losses() override;
  void add_checkpoint_parts(CheckpointParts* parts) override;
  void save_notes(std::map<std::string, std::string>* notes) const override;
  Status restore_notes(const std::map<std::string, std::string>& notes) override;

 private:
  TextStage(const TextStageOptions& options, CaptionTokens captions, BatchSampler sampler);
  LossTerms batch_losses(const std::vector<std::size_t>& samples, bool train);

  TextStageOptions options_;
  CaptionTokens captions_;
  BatchSampler sampler_;
  models::ClipTextEncoder text_{nullptr};
  torch::nn::Linear projection_{nullptr};
  models::VqVae body_{nullptr};
  FeatureNormalizer normalizer_{nullptr};
  std::vector<std::size_t> validation_;
  std::mt19937_64 crop_;
};

}  // namespace t2mx::train
