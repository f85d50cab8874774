// Per-dimension feature normalisation of one modality, (x - mean) / std, as a module with two
// buffers so a checkpoint carries exactly the statistics a model was trained with (module
// "norm_body" / "norm_hand" / "norm_face"; the converter writes these into the model file).
// The statistics come from the packed dataset's train split (training/data: population std, no
// floor); here std is floored at kMinStd so constant dimensions (e.g. a rest-pose channel) stay
// finite.
#pragma once

#include <torch/torch.h>

#include "runtime/core/result.h"
#include "training/data/preprocess/normalization_stats.h"

namespace t2mx::train {

inline constexpr float kMinStd = 1e-3f;

class FeatureNormalizerImpl : public torch::nn::Module {
 public:
  explicit FeatureNormalizerImpl(int dim);
  // Copies `stats` (dim values each) into the buffers, flooring std. kInvalidArgument naming
  // `what` when the sizes differ or no frame was measured.
  Status set_stats(const data::ModalityStats& stats, const char* what);
  torch::Tensor normalize(const torch::Tensor& x) const;    // (..., dim)
  torch::Tensor denormalize(const torch::Tensor& x) const;  // (..., dim)

  torch::Tensor mean;    // (dim) buffer
  torch::Tensor stddev;  // (dim) buffer "std", >= kMinStd
};
TORCH_MODULE(FeatureNormalizer);

}  // namespace t2mx::train
