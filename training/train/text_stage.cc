// The text-encoder stage (see text_stage.h).
#include "training/train/text_stage.h"

#include <algorithm>
#include <string>

#include "training/models/consistency.h"
#include "training/train/global_batch.h"
#include "training/train/stage_data.h"

namespace t2mx::train {

std::vector<models::Modality> text_aligned_modalities(const models::ModelConfig& config) {
  std::vector<models::Modality> parts = {models::Modality::kBody};
  if (config.text.align_all_parts && config.gpt.hand_branch)
    parts.push_back(models::Modality::kHand);
  if (config.text.align_all_parts && config.gpt.face_branch)
    parts.push_back(models::Modality::kFace);
  return parts;
}

namespace {

// Samples of `split` with at least `window` frames that carry one of `parts`, in index order.
std::vector<std::size_t> samples_with_a_part(const data::PackedDataset& dataset, data::Split split,
                                             const std::vector<models::Modality>& parts,
                                             int window) {
  std::vector<std::size_t> samples;
  for (models::Modality part : parts) {
    const std::vector<std::size_t> with = select_samples(dataset, split, part, false, window);
    samples.insert(samples.end(), with.begin(), with.end());
  }
  std::sort(samples.begin(), samples.end());
  samples.erase(std::unique(samples.begin(), samples.end()), samples.end());
  return samples;
}

}  // namespace

Result<std::unique_ptr<TextStage>> TextStage::create(const TextStageOptions& options) {
  const models::ModelConfig& config = options.config;
  if (!config.text.trainable) {
    return Status::error(StatusCode::kInvalidArgument,
                         "the config's text encoder is frozen CLIP (text.trainable=0): nothing "
                         "to train; give the GPT stage --clip");
  }
  T2MX_RETURN_IF_ERROR(check_batch_split(config.optim.batch_size, options.world_size,
                                         options.collective != nullptr));
  const std::vector<models::Modality> aligned = text_aligned_modalities(config);
  for (models::Modality part : aligned) {
    T2MX_RETURN_IF_ERROR(expert_checkpoint(options.run_dir, part).status());
  }
  const int window = config.optim.window_frames;
  const std::vector<std::size_t> train =
      samples_with_a_part(*options.dataset, data::Split::kTrain, aligned, window);
  if (train.empty()) {
    return Status::error(StatusCode::kInvalidArgument,
                         "--data has no train sample of at least %d frames with a part the text "
                         "is aligned with",
                         window);
  }
  const std::vector<std::size_t> val =
      samples_with_a_part(*options.dataset, data::Split::kVal, aligned, window);
  std::vector<std::size_t> all = train;
  all.insert(all.end(), val.begin(), val.end());
  T2MX_ASSIGN_OR_RETURN(CaptionTokens captions, CaptionTokens::create(*options.dataset, all));
  T2MX_ASSIGN_OR_RETURN(BatchSampler sampler,
                        BatchSampler::create(train, std::vector<ModalityBits>(train.size(), 1),
                                             config.optim.batch_size, options.seed));
  std::unique_ptr<TextStage> stage(new TextStage(options, std::move(captions), std::move(sampler)));
  for (AlignedPart& part : stage->parts_) {
    T2MX_ASSIGN_OR_RETURN(
        part.expert, load_frozen_expert(options.run_dir, config.vq(part.modality), part.modality,
                                        static_cast<int>(part.dim)));
    for (torch::Tensor& p : part.expert.model->parameters()) p.set_requires_grad(false);
    part.expert.model->to(options.device);
    part.expert.normalizer->to(options.device);
    part.projection->to(options.device);
  }
  stage->validation_ = val;
  stage->text_->to(options.device);
  return stage;
}

TextStage::TextStage(const TextStageOptions& options, CaptionTokens captions, BatchSampler sampler)
    : options_(options),
      captions_(std::move(captions)),
      sampler_(std::move(sampler)),
      text_(models::ClipTextEncoder(options.config.text)),
      crop_(options.seed ^ 0x9e3779b97f4a7c15ull) {
  for (models::Modality modality : text_aligned_modalities(options.config)) {
    AlignedPart part;
    part.modality = modality;
    part.dim = modality_dim(options.dataset->header(), modality);
    part.projection =
        torch::nn::Linear(options.config.vq(modality).code_dim, options.config.text.output_dim);
    parts_.push_back(std::move(part));
  }
}

std::vector<torch::Tensor> TextStage::parameters() {
  std::vector<torch::Tensor> parameters = text_->parameters();
  for (AlignedPart& part : parts_) {
    for (const torch::Tensor& p : part.projection->parameters()) parameters.push_back(p);
  }
  return parameters;
}

void TextStage::set_training(bool training) {
  text_->train(training);
  for (AlignedPart& part : parts_) {
    part.projection->train(training);
    part.expert.model->eval();  // frozen
  }
}

LossTerms TextStage::batch_losses(const std::vector<std::size_t>& samples, bool train) {
  const int window = options_.config.optim.window_frames;
  const std::int64_t count = static_cast<std::int64_t>(samples.size());
  // A training batch is the global one (this rank encodes its rows); validation is whole.
  const models::BatchRows rows =
      train ? models::rows_of_rank(count, options_.rank, options_.world_size)
            : models::BatchRows{0, count, count};
  std::vector<data::PackedSampleView> views;  // this rank's rows
  std::vector<int> begins;
  std::vector<text::ClipContext> contexts;
  for (std::int64_t i = 0; i < count; ++i) {
    const data::PackedSampleView sample = options_.dataset->sample(samples[i]);
    const std::size_t span = static_cast<std::size_t>(sample.num_frames - window + 1);
    // Every rank draws every crop and caption (the generator stays the same on all).
    const int begin = static_cast<int>(train ? uniform_below(crop_, span) : (span - 1) / 2);
    const std::vector<text::ClipContext>& captions = captions_.of(samples[i]);
    const text::ClipContext& chosen = captions[train ? uniform_below(crop_, captions.size()) : 0];
    if (!rows.contains(i)) continue;
    views.push_back(sample);
    begins.push_back(begin);
    contexts.push_back(chosen);
  }
  const std::int64_t local = static_cast<std::int64_t>(views.size());
  // Each row's motion feature: the sum of its parts' projected latents (the experts frozen).
  torch::Tensor motion_features = torch::zeros({local, options_.config.text.output_dim},
                                               torch::TensorOptions().device(options_.device));
  for (AlignedPart& part : parts_) {
    std::vector<torch::Tensor> crops;
    std::vector<std::int64_t> with_part;
    for (std::int64_t r = 0; r < local; ++r) {
      const float* part_rows = modality_rows(views[r], part.modality);
      if (part_rows == nullptr) continue;
      crops.push_back(copy_frames(part_rows, part.dim, begins[r], window));
      with_part.push_back(r);
    }
    if (crops.empty()) continue;
    torch::Tensor latents;
    {
      torch::NoGradGuard no_grad;
      const torch::Tensor x =
          part.expert.normalizer->normalize(torch::stack(crops).to(options_.device));
      latents = part.expert.model->encoder->forward(x.transpose(1, 2)).mean(2);  // (n, code_dim)
    }
    motion_features = motion_features.index_add(0, torch::tensor(with_part).to(options_.device),
                                                part.projection->forward(latents));
  }
  const models::ClipBatch batch = models::clip_batch(contexts);
  const torch::Tensor text_features =
      text_->forward(batch.ids.to(options_.device), batch.eot_index.to(options_.device));
  const auto unit = torch::nn::functional::NormalizeFuncOptions().dim(-1);
  // Both embeddings of the global batch, in one all-gather.
  const std::vector<torch::Tensor> e =
      global_rows_with_local_gradient(options_.collective,
                                      {torch::nn::functional::normalize(text_features, unit),
                                       torch::nn::functional::normalize(motion_features, unit)},
                                      rows);
  const torch::Tensor& e1 = e[0];
  const torch::Tensor& e2 = e[1];
  const torch::Tensor valid =
      torch::ones({count, 1}, torch::TensorOptions().dtype(torch::kBool).device(options_.device));
  const torch::Tensor loss = models::symmetric_info_nce(e1.unsqueeze(1), e2.unsqueeze(1), valid,
                                                        options_.config.consistency.temperature);
  return {{"loss", loss}};
}

LossTerms TextStage::train_losses() {
  return batch_losses(sampler_.next_batch(), true);
}

LossTerms TextStage::validation_losses() {
  // One batch of the first val samples: InfoNCE depends on the batch, so it is kept fixed.
  if (validation_.size() < 2) return {};
  const std::size_t count =
      std::min(validation_.size(), static_cast<std::size_t>(options_.config.optim.batch_size));
  return batch_losses(std::vector<std::size_t>(validation_.begin(), validation_.begin() + count),
                      false);
}

void TextStage::add_checkpoint_parts(CheckpointParts* parts) {
  parts->modules.emplace_back("text", text_.ptr().get());
  for (AlignedPart& part : parts_) {
    const std::string suffix = part.modality == models::Modality::kBody
                                   ? ""
                                   : std::string("_") + models::modality_name(part.modality);
    parts->modules.emplace_back("text_motion_projection" + suffix, part.projection.ptr().get());
  }
  parts->generators.emplace_back("crop", &crop_);
}

void TextStage::save_notes(std::map<std::string, std::string>* notes) const {
  save_sampler_note(sampler_, notes);
}

Status TextStage::restore_notes(const std::map<std::string, std::string>& notes) {
  return restore_sampler_note(notes, &sampler_);
}

}  // namespace t2mx::train
