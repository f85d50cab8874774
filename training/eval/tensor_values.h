// A tensor's values as a plain float vector (any dtype, any layout), for the evaluator's
// torch-free halves (metrics, label windows) and its checkpoints' buffers.
#pragma once

#include <vector>

#include <torch/torch.h>

namespace t2mx::eval {

inline std::vector<float> tensor_values(const torch::Tensor& t) {
  const torch::Tensor c = t.to(torch::kFloat).contiguous();
  return std::vector<float>(c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
}

}  // namespace t2mx::eval
