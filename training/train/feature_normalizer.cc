// Feature normalisation buffers (see feature_normalizer.h).
#include "training/train/feature_normalizer.h"

#include <algorithm>

namespace t2mx::train {

FeatureNormalizerImpl::FeatureNormalizerImpl(int dim) {
  mean = register_buffer("mean", torch::zeros({dim}));
  stddev = register_buffer("std", torch::ones({dim}));
}

Status FeatureNormalizerImpl::set_stats(const data::ModalityStats& stats, const char* what) {
  const std::size_t dim = static_cast<std::size_t>(mean.size(0));
  if (stats.frames == 0 || stats.mean.size() != dim || stats.std.size() != dim) {
    return Status::error(StatusCode::kInvalidArgument,
                         "%s statistics: %llu frames, %zu means for %zu dimensions", what,
                         static_cast<unsigned long long>(stats.frames), stats.mean.size(), dim);
  }
  torch::NoGradGuard no_grad;
  auto m = mean.accessor<float, 1>();
  auto s = stddev.accessor<float, 1>();
  for (std::size_t i = 0; i < dim; ++i) {
    m[i] = stats.mean[i];
    s[i] = std::max(stats.std[i], kMinStd);
  }
  return Status::success();
}

torch::Tensor FeatureNormalizerImpl::normalize(const torch::Tensor& x) const {
  return (x - mean) / stddev;
}

torch::Tensor FeatureNormalizerImpl::denormalize(const torch::Tensor& x) const {
  return x * stddev + mean;
}

}  // namespace t2mx::train
