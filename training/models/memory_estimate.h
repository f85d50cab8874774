// How much memory one optimizer step of a training stage needs, estimated from the config alone
// (torch-free), so that a batch that cannot fit is refused with a message naming
// optim.batch_size before any module is built, instead of the process being killed (or LibTorch
// throwing) minutes into a run.
//
// The estimate counts what must be resident at once: every trainable parameter four times
// (weight, gradient, AdamW's two moments), frozen weights once, and the activations autograd keeps
// for the backward pass of one batch (per layer: the linear and norm outputs, the attention
// scores and their softmax, convolution and GRU outputs, the logits and the contrastive score
// matrices), in fp32. It leaves out allocator slack and transient temporaries, so it is a floor
// rather than a bound: a run it refuses cannot fit; one it accepts usually does.
#pragma once

#include <cstdint>
#include <string>

#include "runtime/core/status.h"
#include "training/models/model_config.h"

namespace t2mx::models {

// Parameter counts of the modules a stage builds (numel, as LibTorch counts them).
struct ParameterCounts {
  std::uint64_t trainable = 0;  // updated by the stage's optimizer
  std::uint64_t frozen = 0;     // weights and buffers held but not trained
};

// Each count follows the module definitions (vq_vae.h, text_encoder.h, gpt.h, consistency.h);
// tests/models checks them against the built modules.
std::uint64_t vq_parameter_count(const VqConfig& config);  // encoder + decoder (codebook apart)
std::uint64_t text_encoder_parameter_count(const TextEncoderConfig& config);
std::uint64_t gpt_parameter_count(const GptConfig& config);  // trainable ones (not pos_embed)
std::uint64_t consistency_parameter_count(int codebook_size, const ConsistencyConfig& config);

ParameterCounts stage_parameter_counts(const ModelConfig& config, TrainingStageKind stage);

struct StepMemoryEstimate {
  std::uint64_t parameter_bytes = 0;   // weights, gradients and AdamW moments
  std::uint64_t activation_bytes = 0;  // kept for backward, one batch of optim.batch_size
  // Saturates at the largest value rather than wrapping.
  std::uint64_t total() const {
    const std::uint64_t sum = parameter_bytes + activation_bytes;
    return sum < parameter_bytes ? ~std::uint64_t{0} : sum;
  }
};

// The estimate of one step of `stage` (the VQ stage: the largest of the three experts).
StepMemoryEstimate estimate_step_memory(const ModelConfig& config, TrainingStageKind stage);

// kOutOfMemory naming optim.batch_size (with the estimate, what is available, and the
// largest batch that would fit) when estimate_step_memory exceeds `available_bytes`; success
// otherwise, and when `available_bytes` is 0 (unknown).
Status check_step_fits_memory(const ModelConfig& config, TrainingStageKind stage,
                              std::uint64_t available_bytes);

}  // namespace t2mx::models
