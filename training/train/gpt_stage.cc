// The multi-indexing GPT stage (see gpt_stage.h).
#include "training/train/gpt_stage.h"

#include <filesystem>

#include "training/train/frozen_expert.h"
#include "training/train/global_batch.h"
#include "training/train/stage_data.h"
#include "training/train/validation_batches.h"

namespace t2mx::train {
namespace {

Result<FrozenExpert> load_expert(const GptStageOptions& options, models::Modality modality) {
  return load_frozen_expert(options.run_dir, options.config.vq(modality), modality,
                            static_cast<int>(modality_dim(options.dataset->header(), modality)));
}

}  // namespace

std::size_t window_targets(std::size_t codes, int block_size) {
  return std::min<std::size_t>(codes + 1, static_cast<std::size_t>(block_size));
}

Result<std::unique_ptr<GptStage>> GptStage::create(const GptStageOptions& options) {
  const models::ModelConfig& config = options.config;
  const data::PackedDataset& dataset = *options.dataset;
  T2MX_RETURN_IF_ERROR(check_batch_split(config.optim.batch_size, options.world_size,
                                         options.collective != nullptr));
  const int unit = 1 << config.body.down_t;
  if ((config.gpt.hand_branch && config.hand.down_t != config.body.down_t) ||
      (config.gpt.face_branch && config.face.down_t != config.body.down_t)) {
    return Status::error(StatusCode::kInvalidArgument,
                         "hand/face down_t must equal body.down_t (%d): branches predict tokens "
                         "at the body's positions",
                         config.body.down_t);
  }
  // Fail fast, before any module is built, when an expert is missing.
  for (models::Modality modality :
       {models::Modality::kBody, models::Modality::kHand, models::Modality::kFace}) {
    if ((modality == models::Modality::kHand && !config.gpt.hand_branch) ||
        (modality == models::Modality::kFace && !config.gpt.face_branch)) {
      continue;
    }
    T2MX_RETURN_IF_ERROR(expert_checkpoint(options.run_dir, modality).status());
  }
  std::vector<std::size_t> train =
      select_samples(dataset, data::Split::kTrain, models::Modality::kBody, false, unit);
  if (train.empty()) {
    return Status::error(StatusCode::kInvalidArgument, "--data has no body-bearing train sample");
  }
  std::vector<std::size_t> val =
      select_samples(dataset, data::Split::kVal, models::Modality::kBody, false, unit);
  std::vector<std::size_t> all = train;
  all.insert(all.end(), val.begin(), val.end());
  T2MX_ASSIGN_OR_RETURN(CaptionTokens captions, CaptionTokens::create(dataset, all));
  std::unique_ptr<GptStage> stage(new GptStage(options, std::move(captions)));

  {
    torch::NoGradGuard no_grad;
    T2MX_ASSIGN_OR_RETURN(FrozenExpert body, load_expert(options, models::Modality::kBody));
    stage->gpt_->trans_base->set_body_codebook(body.model->quantizer->codebook);
    FrozenExpert hand, face;
    if (config.gpt.hand_branch) {
      T2MX_ASSIGN_OR_RETURN(hand, load_expert(options, models::Modality::kHand));
    }
    if (config.gpt.face_branch) {
      T2MX_ASSIGN_OR_RETURN(face, load_expert(options, models::Modality::kFace));
    }
    for (std::size_t index : all) {
      const data::PackedSampleView sample = dataset.sample(index);
      Tokens& tokens = stage->tokens_[index];
      const auto header = dataset.header();
      tokens.body = encode_sample(body, sample, models::Modality::kBody, header.body_dim, unit);
      if (hand.model && has_modality(sample, models::Modality::kHand)) {
        tokens.hand = encode_sample(hand, sample, models::Modality::kHand, header.hand_dim, unit);
      }
      if (face.model && has_modality(sample, models::Modality::kFace)) {
        tokens.face = encode_sample(face, sample, models::Modality::kFace, header.face_dim, unit);
      }
    }
  }

  const std::string text_checkpoint = options.run_dir + "/text.ckpt";
  if (std::filesystem::exists(text_checkpoint)) {
    CheckpointParts parts;
    parts.modules = {{"text", stage->text_.ptr().get()}};
    parts.torch_cpu_generator = false;
    T2MX_ASSIGN_OR_RETURN(const CheckpointMeta meta,
                          load_checkpoint(text_checkpoint, parts, "text"));
    (void)meta;
  } else if (!options.clip.empty()) {
    T2MX_RETURN_IF_ERROR(models::load_clip_text_torchscript(stage->text_, options.clip));
  } else if (!config.text.trainable) {
    return Status::error(StatusCode::kInvalidArgument,
                         "the config's text encoder is frozen (text.trainable=0): give --clip "
                         "CLIP_TEXT.pt or train it with t2mx-train text");
  }

  std::vector<ModalityBits> bits;
  for (std::size_t index : train) {
    const Tokens& tokens = stage->tokens_[index];
    if (window_targets(tokens.body.size(), config.gpt.block_size) <= tokens.body.size()) {
      ++stage->long_train_motions_;
    }
    bits.push_back(static_cast<ModalityBits>(kBodyBit | (tokens.hand.empty() ? 0 : kHandBit) |
                                             (tokens.face.empty() ? 0 : kFaceBit)));
  }
  T2MX_ASSIGN_OR_RETURN(BatchSampler sampler,
                        BatchSampler::create(train, bits, config.optim.batch_size, options.seed));
  stage->sampler_ = std::make_unique<BatchSampler>(std::move(sampler));
  stage->validation_ = val;
  stage->gpt_->to(options.device);
  stage->text_->to(options.device);
  if (stage->extractors_) stage->extractors_->to(options.device);
  try {
    T2MX_RETURN_IF_ERROR(stage->pretrain_consistency(train));
  } catch (const std::exception& e) {
    return Status::error(StatusCode::kInternal, "consistency pre-training: %s", e.what());
  }
  return stage;
}

GptStage::GptStage(const GptStageOptions& options, CaptionTokens captions)
    : options_(options),
      captions_(std::move(captions)),
      gpt_(models::MultiIndexGpt(options.config.gpt)),
      text_(models::ClipTextEncoder(options.config.text)),
      crop_(options.seed ^ 0x2545f4914f6cdd1dull) {
  if (models::consistency_applies(options.config)) {
    extractors_ =
        models::ConsistencyExtractors(options.config.gpt.codebook_size, options.config.consistency);
  }
  gpt_->set_batch_rows(&rows_);
}

std::vector<std::string> GptStage::loss_names() const {
  return {"loss", "body", "hand", "face", "consistency"};
}

// Cross-entropies (eq. 4) and InfoNCE (eq. 6): natural-log losses.
std::vector<std::string> GptStage::loss_units() const {
  return {"nats", "nats", "nats", "nats", "nats"};
}

std::vector<torch::Tensor> GptStage::parameters() {
  std::vector<torch::Tensor> parameters;
  for (const torch::Tensor& p : gpt_->parameters()) {
    if (p.requires_grad()) parameters.push_back(p);
  }
  if (extractors_ && options_.config.consistency.finetune) {
    for (const torch::Tensor& p : extractors_->parameters()) parameters.push_back(p);
  }
  if (options_.config.text.trainable) {
    for (const torch::Tensor& p : text_->parameters()) parameters.push_back(p);
  }
  return parameters;
}

void GptStage::set_training(bool training) {
  gpt_->train(training);
  text_->train(training && options_.config.text.trainable);
  if (extractors_) extractors_->train(training && options_.config.consistency.finetune);
}

Status GptStage::pretrain_consistency(const std::vector<std::size_t>& train) {
  const models::ModelConfig& config = options_.config;
  if (!extractors_ || config.consistency.pretrain_steps <= 0) return Status::success();
  std::vector<std::size_t> paired;  // samples with a pair to be consistent about
  for (const std::size_t i : train) {
    const Tokens& t = tokens_.at(i);
    if (!t.hand.empty() || !t.face.empty()) paired.push_back(i);
  }
  const std::size_t batch = static_cast<std::size_t>(config.optim.batch_size);
  if (paired.size() < 2) {
    return Status::error(StatusCode::kInvalidArgument,
                         "consistency.pretrain_steps: %zu train samples have hand or face tokens, "
                         "too few for a contrastive batch",
                         paired.size());
  }
  const std::int64_t classes = config.gpt.codebook_size + 1, pad = config.gpt.codebook_size + 1;
  // Ground truth as the branches' "logits": softmax of 30 * one-hot is the one-hot to 1e-12.
  const auto truth_logits = [&](const torch::Tensor& targets) {
    return torch::one_hot(targets.clamp_max(classes - 1), classes).to(torch::kFloat) * 30.0;
  };
  models::ConsistencyConfig consistency = config.consistency;
  consistency.one_hot = models::ConsistencyOneHot::kGroundTruth;
  torch::optim::AdamW optimizer(
      extractors_->parameters(),
      torch::optim::AdamWOptions(config.optim.gpt.learning_rate).weight_decay(0.0));
  std::mt19937_64 random(options_.seed ^ 0x9E3779B97F4A7C15ull);
  extractors_->train(true);
  for (int step = 0; step < config.consistency.pretrain_steps; ++step) {
    std::vector<std::size_t> samples;
    for (std::size_t b = 0; b < std::min(batch, paired.size()); ++b)
      samples.push_back(paired[uniform_below(random, paired.size())]);
    const models::GptTargets targets = batch_targets(samples);
    models::GptLogits logits;
    logits.body = truth_logits(targets.body);
    if (config.gpt.hand_branch) logits.hand = truth_logits(targets.hand);
    if (config.gpt.face_branch) logits.face = truth_logits(targets.face);
    const models::ConsistencyLoss loss =
        models::consistency_loss(consistency, extractors_, logits, targets, pad);
    optimizer.zero_grad();
    loss.total.backward();
    optimizer.step();
  }
  if (!config.consistency.finetune) {
    for (torch::Tensor& p : extractors_->parameters()) p.requires_grad_(false);
  }
  return Status::success();
}

models::GptTargets GptStage::batch_targets(const std::vector<std::size_t>& samples) const {
  const models::GptConfig& g = options_.config.gpt;
  const std::int64_t end = g.codebook_size, pad = g.codebook_size + 1;
  const std::size_t batch = samples.size();
  // Per sample: "codes, END" from the motion's first token (as generation starts from the
  // condition alone), at most block_size targets.
  std::vector<std::size_t> widths(batch);
  std::size_t longest = 1;
  for (std::size_t b = 0; b < batch; ++b) {
    widths[b] = window_targets(tokens_.at(samples[b]).body.size(), g.block_size);
    longest = std::max(longest, widths[b]);
  }
  const auto targets_of = [&](std::vector<std::int64_t> Tokens::*member, torch::Tensor* mask) {
    torch::Tensor targets = torch::full(
        {static_cast<std::int64_t>(batch), static_cast<std::int64_t>(longest)}, pad, torch::kLong);
    auto t = targets.accessor<std::int64_t, 2>();
    std::vector<std::uint8_t> present(batch, 0);
    for (std::size_t b = 0; b < batch; ++b) {
      const std::vector<std::int64_t>& codes = tokens_.at(samples[b]).*member;
      if (codes.empty()) continue;
      present[b] = 1;
      for (std::size_t i = 0; i < widths[b]; ++i) {
        t[b][i] = i < codes.size() ? codes[i] : (i == codes.size() ? end : pad);
      }
    }
    if (mask != nullptr) {
      *mask = torch::tensor(std::vector<std::int64_t>(present.begin(), present.end()))
                  .to(torch::kBool)
                  .to(options_.device);
    }
    return targets.to(options_.device);
  };
  models::GptTargets targets;
  targets.body = targets_of(&Tokens::body, nullptr);
  targets.hand = targets_of(&Tokens::hand, &targets.hand_mask);
  targets.face = targets_of(&Tokens::face, &targets.face_mask);
  return targets;
}

const std::vector<std::int64_t>& GptStage::body_tokens(std::size_t sample) const {
  return tokens_.at(sample).body;
}

LossTerms GptStage::batch_losses(const std::vector<std::size_t>& samples, bool train) {
  const models::GptConfig& g = options_.config.gpt;
  const std::int64_t batch = static_cast<std::int64_t>(samples.size());
  // A training batch is the global one, of which this rank computes its rows; validation is
  // whole on every rank.
  rows_ = train ? models::rows_of_rank(batch, options_.rank, options_.world_size)
                : models::BatchRows{0, batch, batch};
  std::vector<text::ClipContext> contexts;
  for (std::int64_t i = 0; i < batch; ++i) {
    const std::vector<text::ClipContext>& captions = captions_.of(samples[i]);
    const text::ClipContext& chosen = captions[train ? uniform_below(crop_, captions.size()) : 0];
    if (rows_.contains(i)) contexts.push_back(chosen);
  }
  const models::GptTargets targets = batch_targets(samples);
  torch::Tensor inputs = targets.body.slice(1, 0, targets.body.size(1) - 1);
  if (train) inputs = models::corrupt_input_tokens(inputs, g.pkeep, g.codebook_size);
  inputs = inputs.slice(0, rows_.first, rows_.first + rows_.count);

  const models::ClipBatch text = models::clip_batch(contexts);
  torch::Tensor features;
  if (options_.config.text.trainable) {
    features = text_->forward(text.ids.to(options_.device), text.eot_index.to(options_.device));
  } else {
    torch::NoGradGuard no_grad;
    features = text_->forward(text.ids.to(options_.device), text.eot_index.to(options_.device));
  }
  const models::GptLogits local = gpt_->forward(features, inputs);
  // Every branch's logits of the global batch, in one all-gather.
  const std::vector<torch::Tensor> global = global_rows_with_local_gradient(
      options_.collective, {local.body, local.hand, local.face}, rows_);
  models::GptLogits logits;
  logits.body = global[0];
  logits.hand = global[1];
  logits.face = global[2];
  const models::FinalLoss loss = models::final_loss(
      g, options_.config.consistency, extractors_ ? &extractors_ : nullptr, logits, targets);
  return {{"loss", loss.total},
          {"body", loss.gpt.body.detach()},
          {"hand", loss.gpt.hand.detach()},
          {"face", loss.gpt.face.detach()},
          {"consistency", loss.consistency.total.detach()}};
}

LossTerms GptStage::train_losses() {
  return batch_losses(sampler_->next_batch(), true);
}

LossTerms GptStage::validation_losses() {
  return mean_over_validation_batches(
      validation_.size(), static_cast<std::size_t>(options_.config.optim.batch_size),
      static_cast<std::size_t>(options_.max_validation_batches), loss_names(),
      [&](std::size_t first, std::size_t end) {
        return batch_losses(
            std::vector<std::size_t>(validation_.begin() + first, validation_.begin() + end),
            false);
      });
}

void GptStage::add_checkpoint_parts(CheckpointParts* parts) {
  parts->modules.emplace_back("gpt", gpt_.ptr().get());
  parts->modules.emplace_back("text", text_.ptr().get());
  if (extractors_) parts->modules.emplace_back("consistency", extractors_.ptr().get());
  parts->generators.emplace_back("crop", &crop_);
}

void GptStage::save_notes(std::map<std::string, std::string>* notes) const {
  save_sampler_note(*sampler_, notes);
}

Status GptStage::restore_notes(const std::map<std::string, std::string>& notes) {
  return restore_sampler_note(notes, sampler_.get());
}

}  // namespace t2mx::train
