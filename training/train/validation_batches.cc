// Batched validation mean (validation_batches.h).
#include "training/train/validation_batches.h"

#include <algorithm>

namespace t2mx::train {

LossTerms mean_over_validation_batches(std::size_t available, std::size_t batch_size,
                                       std::size_t max_batches,
                                       const std::vector<std::string>& names,
                                       const ValidationBatchFn& batch) {
  if (available == 0) return {};
  const std::size_t count = std::min(available, batch_size * max_batches);
  std::vector<double> sums(names.size(), 0.0);
  for (std::size_t first = 0; first < count; first += batch_size) {
    const std::size_t end = std::min(count, first + batch_size);
    const LossTerms terms = batch(first, end);
    for (std::size_t k = 0; k < terms.size() && k < sums.size(); ++k) {
      sums[k] += terms[k].second.item<double>() * static_cast<double>(end - first);
    }
  }
  LossTerms mean;
  for (std::size_t k = 0; k < names.size(); ++k) {
    mean.emplace_back(names[k], torch::tensor(sums[k] / static_cast<double>(count)));
  }
  return mean;
}

}  // namespace t2mx::train
