// The text-encoder stage (see text_stage.h).
#include "training/train/text_stage.h"

#include <filesystem>

#include "training/models/consistency.h"
#include "training/train/global_batch.h"
#include "training/train/stage_data.h"

namespace t2mx::train {

Result<std::unique_ptr<TextStage>> TextStage::create(const TextStageOptions& options) {
  const models::ModelConfig& config = options.config;
  if (!config.text.trainable) {
    return Status::error(StatusCode::kInvalidArgument,
                         "the config's text encoder is frozen CLIP (text.trainable=0): nothing "
                         "to train; give the GPT stage --clip");
  }
  T2MX_RETURN_IF_ERROR(check_batch_split(config.optim.batch_size, options.world_size,
                                         options.collective != nullptr));
  const std::string path = options.run_dir + "/vq_body.ckpt";
  if (!std::filesystem::exists(path)) {
    return Status::error(StatusCode::kNotFound,
                         "%s is missing: run t2mx-train vq --modality body first", path.c_str());
  }
  const int window = config.optim.window_frames;
  const std::vector<std::size_t> train =
      select_samples(*options.dataset, data::Split::kTrain, models::Modality::kBody, false, window);
  if (train.empty()) {
    return Status::error(StatusCode::kInvalidArgument,
                         "--data has no body train sample of at least %d frames", window);
  }
  const std::vector<std::size_t> val =
      select_samples(*options.dataset, data::Split::kVal, models::Modality::kBody, false, window);
  std::vector<std::size_t> all = train;
  all.insert(all.end(), val.begin(), val.end());
  T2MX_ASSIGN_OR_RETURN(CaptionTokens captions, CaptionTokens::create(*options.dataset, all));
  T2MX_ASSIGN_OR_RETURN(BatchSampler sampler,
                        BatchSampler::create(train, std::vector<ModalityBits>(train.size(), 1),
                                             config.optim.batch_size, options.seed));
  std::unique_ptr<TextStage> stage(new TextStage(options, std::move(captions), std::move(sampler)));
  CheckpointParts parts;
  parts.modules = {{"vq_body", stage->body_.ptr().get()},
                   {"norm_body", stage->normalizer_.ptr().get()}};
  parts.torch_cpu_generator = false;
  T2MX_ASSIGN_OR_RETURN(const CheckpointMeta meta, load_checkpoint(path, parts, "vq_body"));
  (void)meta;
  stage->body_->eval();
  for (torch::Tensor& p : stage->body_->parameters()) p.set_requires_grad(false);
  stage->validation_ = val;
  stage->body_->to(options.device);
  stage->normalizer_->to(options.device);
  stage->text_->to(options.device);
  stage->projection_->to(options.device);
  return stage;
}

TextStage::TextStage(const TextStageOptions& options, CaptionTokens captions, BatchSampler sampler)
    : options_(options),
      captions_(std::move(captions)),
      sampler_(std::move(sampler)),
      text_(models::ClipTextEncoder(options.config.text)),
      projection_(torch::nn::Linear(options.config.body.code_dim, options.config.text.output_dim)),
      body_(models::VqVae(options.config.body)),
      normalizer_(FeatureNormalizer(
          static_cast<int>(modality_dim(options.dataset->header(), models::Modality::kBody)))),
      crop_(options.seed ^ 0x9e3779b97f4a7c15ull) {}

std::vector<torch::Tensor> TextStage::parameters() {
  std::vector<torch::Tensor> parameters = text_->parameters();
  for (const torch::Tensor& p : projection_->parameters()) parameters.push_back(p);
  return parameters;
}

void TextStage::set_training(bool training) {
  text_->train(training);
  projection_->train(training);
  body_->eval();  // frozen
}

LossTerms TextStage::batch_losses(const std::vector<std::size_t>& samples, bool train) {
  const int window = options_.config.optim.window_frames;
  const std::size_t dim = modality_dim(options_.dataset->header(), models::Modality::kBody);
  const std::int64_t count = static_cast<std::int64_t>(samples.size());
  // A training batch is the global one (this rank encodes its rows); validation is whole.
  const models::BatchRows rows =
      train ? models::rows_of_rank(count, options_.rank, options_.world_size)
            : models::BatchRows{0, count, count};
  std::vector<torch::Tensor> crops;
  std::vector<text::ClipContext> contexts;
  for (std::int64_t i = 0; i < count; ++i) {
    const data::PackedSampleView sample = options_.dataset->sample(samples[i]);
    const std::size_t span = static_cast<std::size_t>(sample.num_frames - window + 1);
    // Every rank draws every crop and caption (the generator stays the same on all).
    const int begin = static_cast<int>(train ? uniform_below(crop_, span) : (span - 1) / 2);
    const std::vector<text::ClipContext>& captions = captions_.of(samples[i]);
    const text::ClipContext& chosen = captions[train ? uniform_below(crop_, captions.size()) : 0];
    if (!rows.contains(i)) continue;
    crops.push_back(copy_frames(sample.body, dim, begin, window));
    contexts.push_back(chosen);
  }
  torch::Tensor motion_latents;
  {
    torch::NoGradGuard no_grad;
    const torch::Tensor x = normalizer_->normalize(torch::stack(crops).to(options_.device));
    motion_latents = body_->encoder->forward(x.transpose(1, 2)).mean(2);  // (B, code_dim)
  }
  const models::ClipBatch batch = models::clip_batch(contexts);
  const torch::Tensor text_features =
      text_->forward(batch.ids.to(options_.device), batch.eot_index.to(options_.device));
  const auto unit = torch::nn::functional::NormalizeFuncOptions().dim(-1);
  // Both embeddings of the global batch, in one all-gather.
  const std::vector<torch::Tensor> e = global_rows_with_local_gradient(
      options_.collective,
      {torch::nn::functional::normalize(text_features, unit),
       torch::nn::functional::normalize(projection_->forward(motion_latents), unit)},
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
  parts->modules.emplace_back("text_motion_projection", projection_.ptr().get());
  parts->generators.emplace_back("crop", &crop_);
}

void TextStage::save_notes(std::map<std::string, std::string>* notes) const {
  save_sampler_note(sampler_, notes);
}

Status TextStage::restore_notes(const std::map<std::string, std::string>& notes) {
  return restore_sampler_note(notes, &sampler_);
}

}  // namespace t2mx::train
