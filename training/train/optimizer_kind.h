// Which optimizer the training loop steps with (trainer.h), a run option (--optimizer).
#pragma once

namespace t2mx::train {

// AdamW (training) or plain SGD (no momentum, no weight decay: what the data-parallel equality
// test compares, as its update is linear in the gradient).
enum class OptimizerKind { kAdamW, kSgd };

inline const char* optimizer_name(OptimizerKind kind) {
  return kind == OptimizerKind::kSgd ? "sgd" : "adamw";
}

}  // namespace t2mx::train
