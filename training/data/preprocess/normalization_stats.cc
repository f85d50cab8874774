// Normalisation statistics accumulator (see normalization_stats.h).
#include "training/data/preprocess/normalization_stats.h"

#include <algorithm>
#include <cmath>

namespace t2mx::data {

StatsAccumulator::StatsAccumulator(int dim)
    : dim_(dim), shift_(dim, 0.0), sum_(dim, 0.0), sum_squares_(dim, 0.0) {}

void StatsAccumulator::add(const float* rows, std::uint64_t count) {
  if (count == 0) return;
  if (frames_ == 0) {
    for (int d = 0; d < dim_; ++d) shift_[d] = rows[d];
  }
  for (std::uint64_t r = 0; r < count; ++r) {
    const float* row = rows + r * static_cast<std::uint64_t>(dim_);
    for (int d = 0; d < dim_; ++d) {
      const double x = row[d] - shift_[d];
      sum_[d] += x;
      sum_squares_[d] += x * x;
    }
  }
  frames_ += count;
}

ModalityStats StatsAccumulator::finish() const {
  ModalityStats out;
  out.frames = frames_;
  out.mean.assign(dim_, 0.0f);
  out.std.assign(dim_, 0.0f);
  if (frames_ == 0) return out;
  const double n = static_cast<double>(frames_);
  for (int d = 0; d < dim_; ++d) {
    const double mean = sum_[d] / n;
    const double var = std::max(0.0, sum_squares_[d] / n - mean * mean);
    out.mean[d] = static_cast<float>(shift_[d] + mean);
    out.std[d] = static_cast<float>(std::sqrt(var));
  }
  return out;
}

}  // namespace t2mx::data
