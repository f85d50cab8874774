// A small real TrainingStage for the loop's tests: a two-layer MLP with dropout fitting a noisy
// linear target. It draws batches from the BatchSampler (two modality kinds, so the guarantee
// swaps samples in) and jitters its inputs with its own std::mt19937_64, so resuming must restore
// the module, AdamW, the torch CPU generator (dropout), the sampler state and the jitter
// generator to give the same losses.
#pragma once

#include <torch/torch.h>

#include <map>
#include <random>
#include <string>
#include <vector>

#include "training/train/batch_sampler.h"
#include "training/train/training_stage.h"

namespace t2mx::train {

class RegressionStage : public TrainingStage {
 public:
  static constexpr int kSamples = 48;
  static constexpr int kInputs = 4;

  explicit RegressionStage(std::uint64_t seed)
      : net_(torch::nn::Linear(kInputs, 16), torch::nn::ReLU(), torch::nn::Dropout(0.2),
             torch::nn::Linear(16, 1)),
        jitter_(seed ^ 0x5eedu) {
    // Fixed data, independent of the torch generator.
    std::mt19937_64 data_rng(1234);
    std::normal_distribution<float> normal;
    inputs_ = torch::empty({kSamples, kInputs});
    targets_ = torch::empty({kSamples, 1});
    auto in = inputs_.accessor<float, 2>();
    auto out = targets_.accessor<float, 2>();
    std::vector<std::size_t> pool;
    std::vector<ModalityBits> bits;
    for (int i = 0; i < kSamples; ++i) {
      float y = 0.3f;
      for (int j = 0; j < kInputs; ++j) {
        in[i][j] = normal(data_rng);
        y += (j + 1) * 0.5f * in[i][j];
      }
      out[i][0] = y;
      if (i < 40) {
        pool.push_back(i);
        bits.push_back(i % 9 == 0 ? (kBodyBit | kFaceBit) : kBodyBit);
      }
    }
    sampler_ = std::make_unique<BatchSampler>(
        std::move(BatchSampler::create(pool, bits, 6, seed).value()));
  }

  std::string name() const override { return "regression"; }
  std::vector<std::string> loss_names() const override { return {"loss", "abs_error"}; }
  // Mean squared and mean absolute error of a unitless target.
  std::vector<std::string> loss_units() const override { return {"squared error", "abs error"}; }
  std::vector<torch::Tensor> parameters() override { return net_->parameters(); }
  void set_training(bool training) override { net_->train(training); }

  LossTerms train_losses() override {
    const std::vector<std::size_t> batch = sampler_->next_batch();
    std::vector<std::int64_t> rows(batch.begin(), batch.end());
    const torch::Tensor index = torch::tensor(rows, torch::kLong);
    torch::Tensor x = inputs_.index_select(0, index).clone();
    std::uniform_real_distribution<float> jitter(-0.05f, 0.05f);
    auto xa = x.accessor<float, 2>();
    for (int i = 0; i < x.size(0); ++i) xa[i][0] += jitter(jitter_);
    return losses(x, targets_.index_select(0, index));
  }

  LossTerms validation_losses() override {
    const torch::Tensor x = inputs_.slice(0, 40);
    return losses(x, targets_.slice(0, 40));
  }

  void add_checkpoint_parts(CheckpointParts* parts) override {
    parts->modules.emplace_back("net", net_.ptr().get());
    parts->generators.emplace_back("jitter", &jitter_);
  }
  void save_notes(std::map<std::string, std::string>* notes) const override {
    (*notes)["sampler"] = sampler_state_to_text(sampler_->state());
  }
  Status restore_notes(const std::map<std::string, std::string>& notes) override {
    const auto it = notes.find("sampler");
    if (it == notes.end()) return Status::error(StatusCode::kInvalidFile, "note 'sampler' missing");
    T2MX_ASSIGN_OR_RETURN(const SamplerState state, sampler_state_from_text(it->second));
    return sampler_->restore(state);
  }

  torch::nn::Sequential& net() { return net_; }

 private:
  LossTerms losses(const torch::Tensor& x, const torch::Tensor& y) {
    const torch::Tensor prediction = net_->forward(x);
    const torch::Tensor mse = torch::mse_loss(prediction, y);
    return {{"loss", mse}, {"abs_error", (prediction - y).abs().mean().detach()}};
  }

  torch::nn::Sequential net_;
  std::mt19937_64 jitter_;
  torch::Tensor inputs_;
  torch::Tensor targets_;
  std::unique_ptr<BatchSampler> sampler_;
};

}  // namespace t2mx::train
