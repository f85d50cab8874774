// Losses over the whole (global) batch in data-parallel training, for the stages whose loss
// couples a batch's samples (InfoNCE's negatives, per-modality sample means): each rank
// computes its rows, gathers the other ranks' rows, and evaluates the global loss. The other
// rows carry no gradient; this rank's rows carry theirs scaled by the world size, so that the
// trainer's gradient average (the mean over ranks) is the sum of every rank's share, which is
// the gradient of the global loss. Parameters the gathered rows reach on every rank (e.g. the
// consistency extractors) get the whole gradient on each, and their average is that too.
#pragma once

#include <torch/torch.h>

#include <vector>

#include "runtime/core/status.h"
#include "training/models/batch_collective.h"

namespace t2mx::train {

// A stage splits its batch of `batch` samples over `world` ranks in equal slices, and a world
// above one needs the collective. Errors: kInvalidArgument naming optim.batch_size.
Status check_batch_split(int batch, int world, bool have_collective);

// `local` (rows.count rows) -> rows.global rows in global order. Identity when there is no
// collective or the rows are the whole batch (one process), and for an undefined tensor.
torch::Tensor global_rows_with_local_gradient(const models::BatchCollective* collective,
                                              const torch::Tensor& local,
                                              const models::BatchRows& rows);

// The same for several tensors of the same rows (any shapes past the first dimension, one
// dtype), in ONE all-gather: each rank's rows are flattened side by side, gathered, and split
// back. Undefined tensors stay undefined.
std::vector<torch::Tensor> global_rows_with_local_gradient(
    const models::BatchCollective* collective, const std::vector<torch::Tensor>& locals,
    const models::BatchRows& rows);

}  // namespace t2mx::train
