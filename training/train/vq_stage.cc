// The VQ-VAE expert stage (see vq_stage.h).
#include "training/train/vq_stage.h"

#include "training/train/global_batch.h"
#include "training/train/stage_data.h"
#include "training/train/validation_batches.h"

namespace t2mx::train {

Result<std::unique_ptr<VqStage>> VqStage::create(const VqStageOptions& options) {
  const models::Modality modality = options.modality;
  const char* modality_text = models::modality_name(modality);
  const models::VqConfig& vq = options.config.vq(modality);
  const int window = options.config.optim.window_frames;
  const int unit = 1 << vq.down_t;
  if (window <= 0 || window % unit != 0) {
    return Status::error(StatusCode::kInvalidArgument,
                         "optim.window_frames %d must be a positive multiple of 2^down_t = %d",
                         window, unit);
  }
  T2MX_RETURN_IF_ERROR(check_batch_split(options.config.optim.batch_size, options.world_size,
                                         options.collective != nullptr));
  const data::PackedDataset& dataset = *options.dataset;
  const std::size_t dim = modality_dim(dataset.header(), modality);
  if (static_cast<int>(dim) != vq.input_dim) {
    return Status::error(StatusCode::kInvalidArgument,
                         "dataset %s features have %zu dims, config %s.input_dim is %d",
                         modality_text, dim, modality_text, vq.input_dim);
  }
  std::vector<std::size_t> pool =
      select_samples(dataset, data::Split::kTrain, modality, /*high_quality_only=*/true, window);
  if (pool.empty()) {
    return Status::error(StatusCode::kInvalidArgument,
                         "--data has no high-quality train sample with %s of at least %d frames",
                         modality_text, window);
  }
  const std::vector<ModalityBits> bits(pool.size(), ModalityBits{1});
  T2MX_ASSIGN_OR_RETURN(
      BatchSampler sampler,
      BatchSampler::create(pool, bits, options.config.optim.batch_size, options.seed));
  std::unique_ptr<VqStage> stage(new VqStage(options, std::move(sampler)));
  stage->train_count_ = pool.size();
  T2MX_RETURN_IF_ERROR(
      stage->normalizer_->set_stats(modality_stats(dataset.stats(), modality), modality_text));
  stage->normalizer_->to(options.device);
  stage->validation_ =
      select_samples(dataset, data::Split::kVal, modality, /*high_quality_only=*/true, window);
  return stage;
}

VqStage::VqStage(const VqStageOptions& options, BatchSampler sampler)
    : options_(options),
      vq_(options_.config.vq(options.modality)),
      dim_(modality_dim(options.dataset->header(), options.modality)),
      window_(options.config.optim.window_frames),
      model_(models::VqVae(options_.config.vq(options.modality))),
      normalizer_(FeatureNormalizer(static_cast<int>(dim_))),
      sampler_(std::move(sampler)),
      crop_(options.seed ^ 0x7f4a7c159e3779b9ull) {
  model_->to(options.device);
  model_->quantizer->set_collective(options.collective);
}

std::string VqStage::name() const {
  return std::string("vq_") + models::modality_name(options_.modality);
}

std::vector<std::string> VqStage::loss_names() const {
  return {"loss", "reconstruction", "commitment", "velocity", "perplexity"};
}

// Smooth L1 / MSE terms on features standardised by the train statistics (and latents); the
// perplexity counts codes in use.
std::vector<std::string> VqStage::loss_units() const {
  return {"normalised feature units", "normalised feature units", "normalised feature units",
          "normalised feature units", "codes"};
}

std::vector<torch::Tensor> VqStage::parameters() {
  return model_->parameters();
}

void VqStage::set_training(bool training) {
  model_->train(training);
}

LossTerms VqStage::losses(const torch::Tensor& motion) {
  const torch::Tensor x = normalizer_->normalize(motion.to(options_.device));
  const models::VqOutput output = model_->forward(x);
  const models::VqLoss loss = models::vq_loss(vq_, x, output);
  return {{"loss", loss.total},
          {"reconstruction", loss.reconstruction.detach()},
          {"commitment", loss.commitment.detach()},
          {"velocity", loss.velocity.detach()},
          {"perplexity", output.quantizer.perplexity.detach()}};
}

LossTerms VqStage::train_losses() {
  const std::vector<std::size_t> batch = sampler_.next_batch();
  const models::BatchRows rows = models::rows_of_rank(static_cast<std::int64_t>(batch.size()),
                                                      options_.rank, options_.world_size);
  std::vector<torch::Tensor> crops;
  crops.reserve(static_cast<std::size_t>(rows.count));
  for (std::size_t i = 0; i < batch.size(); ++i) {
    const data::PackedSampleView sample = options_.dataset->sample(batch[i]);
    // Every rank draws every crop (the generator stays the same on all); it reads its own.
    const int begin = static_cast<int>(
        uniform_below(crop_, static_cast<std::size_t>(sample.num_frames - window_ + 1)));
    if (!rows.contains(static_cast<std::int64_t>(i))) continue;
    crops.push_back(copy_frames(modality_rows(sample, options_.modality), dim_, begin, window_));
  }
  return losses(torch::stack(crops));
}

LossTerms VqStage::validation_losses() {
  return mean_over_validation_batches(
      validation_.size(), static_cast<std::size_t>(options_.config.optim.batch_size),
      static_cast<std::size_t>(options_.max_validation_batches), loss_names(),
      [&](std::size_t first, std::size_t end) {
        std::vector<torch::Tensor> crops;
        for (std::size_t i = first; i < end; ++i) {
          const data::PackedSampleView sample = options_.dataset->sample(validation_[i]);
          const int begin = (sample.num_frames - window_) / 2;
          crops.push_back(
              copy_frames(modality_rows(sample, options_.modality), dim_, begin, window_));
        }
        return losses(torch::stack(crops));
      });
}

void VqStage::add_checkpoint_parts(CheckpointParts* parts) {
  const std::string modality = models::modality_name(options_.modality);
  parts->modules.emplace_back("vq_" + modality, model_.ptr().get());
  parts->modules.emplace_back("norm_" + modality, normalizer_.ptr().get());
  parts->generators.emplace_back("crop", &crop_);
}

void VqStage::save_notes(std::map<std::string, std::string>* notes) const {
  save_sampler_note(sampler_, notes);
}

Status VqStage::restore_notes(const std::map<std::string, std::string>& notes) {
  return restore_sampler_note(notes, &sampler_);
}

}  // namespace t2mx::train
