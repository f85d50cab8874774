// The VQ-VAE expert stage (paper §3.1): trains one modality's expert on random crops of
// `optim.window_frames` frames of the train-split samples that carry that modality and are
// high-quality (face-only sources train the face expert), normalised with the dataset's train
// statistics, with the loss of eq. (2)-(3) (models::vq_loss). Validation: the centre crop of
// every qualifying val-split sample (at most max_validation_batches batches), no EMA update.
//
// Checkpoint (stage "vq_<modality>"): modules "vq_<modality>" (models::VqVae, EMA state in its
// buffers) and "norm_<modality>" (feature_normalizer.h), generator "crop", note "sampler".
//
// Data-parallel (world_size > 1): every rank draws the same global batch of optim.batch_size
// samples and crops, and encodes only its slice (rows [rank * B / W, (rank + 1) * B / W)); the
// quantizer's statistics are the global batch's (through `collective`), so with the trainer's
// gradient averaging every rank follows the single-process run with the whole batch.
//
// Ownership: borrows the PackedDataset and the collective (they must outlive the stage); owns
// its modules.
#pragma once

#include <memory>
#include <random>

#include "training/data/packed/packed_dataset.h"
#include "training/models/vq_vae.h"
#include "training/train/batch_sampler.h"
#include "training/train/feature_normalizer.h"
#include "training/train/training_stage.h"

namespace t2mx::train {

struct VqStageOptions {
  models::Modality modality = models::Modality::kBody;
  const data::PackedDataset* dataset = nullptr;
  models::ModelConfig config;
  std::uint64_t seed = 1;
  torch::Device device = torch::kCPU;
  int max_validation_batches = 8;
  int rank = 0;
  int world_size = 1;
  const models::BatchCollective* collective = nullptr;  // required when world_size > 1
};

class VqStage : public TrainingStage {
 public:
  // Errors: kInvalidArgument naming what is missing (no qualifying train sample, a window that
  // is not a multiple of 2^down_t, statistics of the wrong size, a dataset dim that is not the
  // config's input_dim, a batch that the world size does not divide).
  static Result<std::unique_ptr<VqStage>> create(const VqStageOptions& options);

  std::string name() const override;
  std::vector<std::string> loss_names() const override;
  std::vector<std::string> loss_units() const override;
  std::vector<torch::Tensor> parameters() override;
  void set_training(bool training) override;
  LossTerms train_losses() override;
  LossTerms validation_losses() override;
  void add_checkpoint_parts(CheckpointParts* parts) override;
  void save_notes(std::map<std::string, std::string>* notes) const override;
  Status restore_notes(const std::map<std::string, std::string>& notes) override;

  models::VqVae& model() { return model_; }
  FeatureNormalizer& normalizer() { return normalizer_; }
  std::size_t train_samples() const { return train_count_; }

 private:
  explicit VqStage(const VqStageOptions& options, BatchSampler sampler);
  LossTerms losses(const torch::Tensor& motion);

  VqStageOptions options_;
  const models::VqConfig& vq_;
  std::size_t dim_;
  int window_;
  models::VqVae model_{nullptr};
  FeatureNormalizer normalizer_{nullptr};
  BatchSampler sampler_;
  std::mt19937_64 crop_;
  std::vector<std::size_t> validation_;
  std::size_t train_count_ = 0;
};

}  // namespace t2mx::train
