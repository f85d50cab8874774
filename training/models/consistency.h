// Consistency learning in joint space (paper §3.3, eq. 6-7): one GRU feature extractor per
// modality reads one-hot(token) concatenated with the branch's softmax, giving a feature e_t per
// position; a symmetric InfoNCE between modality pairs pulls matching samples together. The
// gradient reaches the GPT through the probabilities.
//
// Defaults (ConsistencyConfig): the one-hot is of the branch's own argmax token (so the extractor
// cannot ignore the prediction; kGroundTruth is the alternative), extractors are trained jointly
// with the GPT (they are ordinary parameters in the same optimiser; consistency.pretrain_steps
// trains them first on ground-truth token triples, and consistency.finetune = 0 then freezes
// them), InfoNCE over the batch at each position with the other samples as negatives,
// temperature 0.1, lambda = 1. Guo et al.'s extractor shape ([9]): input Linear, GRU, output
// Linear. The GRU reads both directions (default) or forward only (config.bidirectional = false:
// e_t then depends on tokens <= t; the small config uses it because the GRUs dominate a CPU
// training step).
//
// Eq. (7) is the loss of one motion of T tokens: the mean of L^t over its own T + 1 positions.
// A batch therefore averages per sample (each sample's positions, then the samples), as eq. (4)
// does (gpt_loss), so a long motion weighs as much as a short one. A sample's feature e_t
// depends on that sample alone: the bidirectional GRU reads packed sequences (each sample's
// backward pass starts at its own last target, not at the batch's padded end); a forward GRU's
// e_t never sees later positions, so padding cannot reach it.
#pragma once

#include <torch/torch.h>

#include "training/models/gpt.h"
#include "training/models/model_config.h"

namespace t2mx::models {

class TokenFeatureExtractorImpl : public torch::nn::Module {
 public:
  TokenFeatureExtractorImpl(int classes, const ConsistencyConfig& config);
  // (B, L, 2 * classes) -> (B, L, feature_dim), each row L2-normalised. `lengths` (B) int64,
  // optional: each sample's valid positions, a prefix of its L (>= 1); positions past a
  // sample's length get an undefined feature that callers mask out, and the valid ones do not
  // depend on what the batch pads them with.
  torch::Tensor forward(const torch::Tensor& inputs, const torch::Tensor& lengths = {});

  torch::nn::Linear input_emb{nullptr};
  torch::nn::GRU gru{nullptr};
  torch::nn::Linear output{nullptr};
};
TORCH_MODULE(TokenFeatureExtractor);

// The three extractors (body_extractor, hand_extractor, face_extractor).
class ConsistencyExtractorsImpl : public torch::nn::Module {
 public:
  ConsistencyExtractorsImpl(int codebook_size, const ConsistencyConfig& config);

  TokenFeatureExtractor body_extractor{nullptr};
  TokenFeatureExtractor hand_extractor{nullptr};
  TokenFeatureExtractor face_extractor{nullptr};
};
TORCH_MODULE(ConsistencyExtractors);

struct ConsistencyLoss {
  torch::Tensor total;  // lambda-weighted sum, eq. (6) averaged per sample over positions (7)
  torch::Tensor body_hand;
  torch::Tensor body_face;
  torch::Tensor hand_face;
};

// Extractor input of one branch: cat(one_hot(token), softmax(logits)) over K + 1 classes; the
// token is the argmax of `logits` or `targets` (config.one_hot); PAD positions are all zeros.
torch::Tensor extractor_input(const ConsistencyConfig& config, const torch::Tensor& logits,
                              const torch::Tensor& targets, int pad);

// Symmetric InfoNCE at each position: e1, e2 (B, L, F) normalised; valid (B, L) bool. At
// position t, each valid sample's e1 is scored against the e2 of every sample valid at t (the
// others are negatives), and the other way round. Averaged per sample (eq. 7): the mean over a
// sample's valid positions, then over the samples that have any; 0 when none. Invalid samples
// get exactly zero gradient.
torch::Tensor symmetric_info_nce(const torch::Tensor& e1, const torch::Tensor& e2,
                                 const torch::Tensor& valid, float temperature);

// Eq. (6)-(7) for one batch. A pair counts at the positions that are not PAD in the body targets
// of the samples having both of its modalities (hand_mask / face_mask; body is always present).
// Branches the GPT lacks contribute 0.
ConsistencyLoss consistency_loss(const ConsistencyConfig& config, ConsistencyExtractors& extractors,
                                 const GptLogits& logits, const GptTargets& targets, int pad);

struct FinalLoss {
  torch::Tensor total;  // eq. (7): gpt.total + consistency.total (consistency 0 when disabled)
  GptLoss gpt;
  ConsistencyLoss consistency;
};

// Eq. (7). `extractors` may be null; consistency counts only when config.enabled and extractors
// are given, so runs with and without it differ by one switch.
FinalLoss final_loss(const GptConfig& gpt_config, const ConsistencyConfig& config,
                     ConsistencyExtractors* extractors, const GptLogits& logits,
                     const GptTargets& targets);

}  // namespace t2mx::models
