// What a model needs from data-parallel training to compute a statistic of the whole (global)
// batch when each process holds only its rows: the EMA quantizer quantizes the global batch's
// latents and updates its codebook from them, and a loss over the whole batch
// (training/train/global_batch.h) gathers every process's rows. training/train/process_group.h
// implements it over c10d; a single process needs none (the model uses its own rows).
//
// BatchRows says which rows of a global batch a process holds (the stages slice with it, and
// the GPT's dropout draws its masks for the global batch and keeps those rows).
//
// The calls are collective: every process makes them in the same order with tensors of the same
// shape. They report a lost peer by throwing (a model's forward has no status to return; the
// training loop turns the exception into its Status).
#pragma once

#include <cstdint>

#include <torch/torch.h>

namespace t2mx::models {

// This process's rows [first, first + count) of a global batch of `global` rows (one process:
// first 0, count = global).
struct BatchRows {
  std::int64_t first = 0;
  std::int64_t count = 0;
  std::int64_t global = 0;
  bool whole() const { return count == global; }
  bool contains(std::int64_t row) const { return row >= first && row < first + count; }
};

// Rank `rank` of `world`'s rows of a global batch (world must divide it).
inline BatchRows rows_of_rank(std::int64_t global, int rank, int world) {
  const std::int64_t count = global / world;
  return BatchRows{count * rank, count, global};
}

class BatchCollective {
 public:
  virtual ~BatchCollective() = default;
  // This process's place in rank order (its rows of gather_rows follow those of lower ranks).
  virtual int rank() const = 0;
  // The processes' `rows` (same shape on each) concatenated along dim 0 in rank order: the
  // global batch's rows in global sample order.
  virtual torch::Tensor gather_rows(const torch::Tensor& rows) const = 0;
};

}  // namespace t2mx::models
