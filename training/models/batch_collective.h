// What a model needs from data-parallel training to compute a statistic of the whole (global)
// batch when each process holds only its rows: the EMA quantizer's code sums, counts and
// histogram, and the latents its dead codes are reset from. training/train/process_group.h
// implements it over c10d; a single process needs none (the model uses its own rows).
//
// The calls are collective: every process makes them in the same order with tensors of the same
// shape. They report a lost peer by throwing (a model's forward has no status to return; the
// training loop turns the exception into its Status).
#pragma once

#include <torch/torch.h>

namespace t2mx::models {

class BatchCollective {
 public:
  virtual ~BatchCollective() = default;
  // In place: `tensor` becomes the sum of every process's `tensor`.
  virtual void sum(torch::Tensor& tensor) const = 0;
  // The processes' `rows` (same shape on each) concatenated along dim 0 in rank order: the
  // global batch's rows in global sample order.
  virtual torch::Tensor gather_rows(const torch::Tensor& rows) const = 0;
};

}  // namespace t2mx::models
