// The validation mean the stages share: a stage's fixed validation samples go through in
// batches, and each loss term is averaged weighted by batch size, so the last, smaller batch
// counts for what it holds.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "training/train/training_stage.h"

namespace t2mx::train {

// Terms of the samples [first, end) of the validation set, in `names` order.
using ValidationBatchFn = std::function<LossTerms(std::size_t first, std::size_t end)>;

// Mean of each term over the first min(available, batch_size * max_batches) validation samples,
// taken `batch_size` at a time (batch_size, max_batches > 0); empty when none is available.
LossTerms mean_over_validation_batches(std::size_t available, std::size_t batch_size,
                                       std::size_t max_batches,
                                       const std::vector<std::string>& names,
                                       const ValidationBatchFn& batch);

}  // namespace t2mx::train
