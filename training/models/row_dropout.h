// Dropout whose mask belongs to the global batch: in data-parallel training each process holds
// some rows of a batch, and the mask of each row must be the one a single process with the
// whole batch would draw. So the mask is drawn for all `rows->global` rows (every process
// draws the same, from the same generator state) and this process's rows are kept. Without
// rows (or with the whole batch) it is torch's dropout, draw for draw: noise = bernoulli(1 - p)
// of the input's shape, scaled by 1 / (1 - p).
#pragma once

#include <torch/torch.h>

#include "training/models/batch_collective.h"

namespace t2mx::models {

class RowDropoutImpl : public torch::nn::Module {
 public:
  explicit RowDropoutImpl(double p) : p_(p) {}
  // x (B, ...) with B = rows->count when rows are set; identity in eval mode or at p = 0.
  torch::Tensor forward(const torch::Tensor& x);
  // Borrowed; nullptr: x is the whole batch.
  void set_rows(const BatchRows* rows) { rows_ = rows; }
  double p() const { return p_; }

 private:
  double p_;
  const BatchRows* rows_ = nullptr;
};
TORCH_MODULE(RowDropout);

// Sets `rows` on every RowDropout inside `module`.
void set_dropout_rows(torch::nn::Module& module, const BatchRows* rows);

}  // namespace t2mx::models
