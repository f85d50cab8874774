// The text-encoder stage (configs whose text encoder trains, e.g. `small`: no CLIP weights are
// bundled): CLIP-style contrastive alignment of the text feature with a motion feature, with the
// symmetric InfoNCE of models::symmetric_info_nce (temperature config.consistency.temperature)
// over the batch. The motion feature is the sum, over the parts the sample has, of each frozen
// expert's time-mean encoder latents (RUN_DIR/vq_<part>.ckpt) through a learned linear
// projection per part. The parts are the body and, with text.align_all_parts (the default), the
// hand and face where the config has their GPT branches: aligned with the body alone, the
// encoder need not keep the gesture and expression words, and a GPT that conditions on it
// frozen (the ablation's --experts-from) cannot generate them.
// Batches: random crops of optim.window_frames frames of train samples that carry an aligned
// part, and one of their captions at random. The GPT stage then starts from this encoder.
//
// Data-parallel (world_size > 1): every rank draws the global batch's crops and captions,
// encodes its rows, and gathers both embeddings (global_batch.h) for the InfoNCE over the whole
// batch.
//
// Checkpoint (stage "text"): modules "text", "text_motion_projection" (the body's),
// "text_motion_projection_hand" and "text_motion_projection_face" (when aligned); generator
// "crop"; note "sampler". Ownership: borrows the dataset.
#pragma once

#include <memory>
#include <random>
#include <vector>

#include "training/data/packed/packed_dataset.h"
#include "training/models/batch_collective.h"
#include "training/models/text_encoder.h"
#include "training/models/vq_vae.h"
#include "training/train/batch_sampler.h"
#include "training/train/caption_tokens.h"
#include "training/train/feature_normalizer.h"
#include "training/train/frozen_expert.h"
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

// The parts the text encoder is aligned with under `config`: the body, then the hand and the
// face where text.align_all_parts and the GPT has their branch.
std::vector<models::Modality> text_aligned_modalities(const models::ModelConfig& config);

class TextStage : public TrainingStage {
 public:
  // Errors: a frozen text config, a missing expert checkpoint of an aligned part, no captioned
  // train sample with an aligned part.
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
  // One part the text is aligned with: its frozen expert and the projection of its time-mean
  // encoder latent into the text feature space.
  struct AlignedPart {
    models::Modality modality;
    std::size_t dim;  // feature columns
    FrozenExpert expert;
    torch::nn::Linear projection{nullptr};
  };

  TextStage(const TextStageOptions& options, CaptionTokens captions, BatchSampler sampler);
  LossTerms batch_losses(const std::vector<std::size_t>& samples, bool train);

  TextStageOptions options_;
  CaptionTokens captions_;
  BatchSampler sampler_;
  models::ClipTextEncoder text_{nullptr};
  std::vector<AlignedPart> parts_;
  std::vector<std::size_t> validation_;
  std::mt19937_64 crop_;
};

}  // namespace t2mx::train
