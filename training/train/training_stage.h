// What the one training loop (trainer.h) needs from a stage (VQ expert, text encoder, GPT): its
// trainable parameters, a loss dict per training batch (the stage draws the batch itself, from
// its own seeded sampler), validation losses, and the modules / generators / sampler state a
// checkpoint must hold to resume exactly. Each stage lives in its own file (vq_stage.h, ...).
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include <torch/torch.h>

#include "runtime/core/status.h"
#include "training/train/checkpoint.h"

namespace t2mx::train {

// Named loss terms of one batch, in loss_names() order. The first is the total that the
// optimizer minimises; the others are logged (they may be detached metrics such as perplexity).
using LossTerms = std::vector<std::pair<std::string, torch::Tensor>>;

class TrainingStage {
 public:
  virtual ~TrainingStage() = default;

  // Checkpoint stage name and file stem: "vq_body", "vq_hand", "vq_face", "text", "gpt".
  virtual std::string name() const = 0;
  // Names of the terms every train_losses() / validation_losses() returns (first = total).
  virtual std::vector<std::string> loss_names() const = 0;
  // The unit of each term, in loss_names() order ("nats", "codes", ...): the loss-curve image
  // puts terms of one unit in one panel and writes the unit on its axis.
  virtual std::vector<std::string> loss_units() const = 0;
  // What the optimizer updates (frozen parts excluded).
  virtual std::vector<torch::Tensor> parameters() = 0;
  // Train / eval mode of every module (dropout, quantizer EMA updates).
  virtual void set_training(bool training) = 0;
  // Draws the next training batch and computes its losses (with the graph).
  virtual LossTerms train_losses() = 0;
  // Mean losses over the stage's fixed validation batches (called in eval mode under
  // NoGradGuard); an empty result means the stage has no validation data.
  virtual LossTerms validation_losses() = 0;
  // Modules and generators to checkpoint (appended to `parts`; names as checkpoint.h says).
  virtual void add_checkpoint_parts(CheckpointParts* parts) = 0;
  // Small state that is not a module or a generator (e.g. sampler positions), as notes.
  virtual void save_notes(std::map<std::string, std::string>* notes) const = 0;
  virtual Status restore_notes(const std::map<std::string, std::string>& notes) = 0;
};

}  // namespace t2mx::train
