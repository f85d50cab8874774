// Data-parallel training's processes: one ProcessGroup per training command, on PyTorch's c10d
// (rendezvous through rank 0's TCPStore at --master HOST:PORT, or a FileStore on a filesystem
// every rank sees). The collectives run on ProcessGroupGloo with CPU tensors, or, for a rank on a
// GPU (ProcessGroupOptions::cuda_device) where LibTorch is built with NCCL (USE_C10D_NCCL), on
// ProcessGroupNCCL with the rank's GPU tensors. World size 1 is the plain single-process run: no
// socket, no store, every collective is the identity.
//
// What it is used for (trainer.h, the stages): every rank draws the same global batch and
// computes its rows; after backward the gradients are averaged in buckets; the quantizer and the
// losses over the whole batch gather rows (BatchCollective, global_batch.h); the logged losses
// and the stop flag are all-reduced so every rank stops at the same step.
//
// A rank that dies or stops answering: each collective waits at most `timeout_seconds`, then the
// call fails (a Status for the loop's own calls; the BatchCollective calls throw, as a model's
// forward must) with a message naming this rank and what it was doing, never a hang.
//
// Ownership: owns the store and the c10d group; not copyable. Calls are collective: every rank
// makes the same calls in the same order with tensors of the same shapes.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <torch/torch.h>

#include "runtime/core/result.h"
#include "training/models/batch_collective.h"
#include "training/train/process_group_options.h"

namespace t2mx::train {

class ProcessGroup : public models::BatchCollective {
 public:
  // Joins the group (waits up to the timeout for every rank). Errors: the options' check;
  // kIoError when the rendezvous or a connection fails (naming the store and this rank).
  static Result<std::unique_ptr<ProcessGroup>> connect(const ProcessGroupOptions& options);
  ~ProcessGroup() override;

  int rank() const override { return rank_; }
  int world_size() const { return world_size_; }
  // Rank 0 writes the run's files (checkpoint, log, images) and shows progress.
  bool leader() const { return rank_ == 0; }
  // "rank 1 of 2" (for messages).
  std::string describe() const;

  // Every parameter's gradient becomes the mean over the ranks (an undefined gradient counts as
  // zeros and becomes defined), through flat buckets of at most kGradientBucketBytes.
  Status average_gradients(const std::vector<torch::Tensor>& parameters);
  // In place, over the ranks: the sum or the maximum of `tensor` (float or int64, CPU or any
  // device LibTorch can copy from).
  Status all_reduce_sum(torch::Tensor& tensor, const char* what);
  Status all_reduce_max(torch::Tensor& tensor, const char* what);

  // Returns once every rank has called it (`what` names the wait in a timeout's message).
  Status barrier(const char* what);

  // models::BatchCollective (throws a std::runtime_error with the Status message on failure).
  torch::Tensor gather_rows(const torch::Tensor& rows) const override;

  // Seconds spent in collectives since connect (the communication share of a step).
  double communication_seconds() const { return communication_seconds_; }

  static constexpr std::size_t kGradientBucketBytes = std::size_t{25} << 20;  // DDP's default

 private:
  struct Connection;
  ProcessGroup(const ProcessGroupOptions& options, std::unique_ptr<Connection> connection);
  Status reduce(torch::Tensor& tensor, bool max, const char* what) const;

  int rank_;
  int world_size_;
  int timeout_seconds_;
  std::unique_ptr<Connection> connection_;  // null for a world of one
  mutable double communication_seconds_ = 0.0;
};

}  // namespace t2mx::train
