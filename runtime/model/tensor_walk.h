// for_each_tensor: visits every tensor of a verified model in file order with its module
// ("text_encoder", "gpt", "body", "hand", "face") and its field path
// ("gpt.branches[0].head.weight"), for `t2mx inspect`, size reports and profilers.
#pragma once

#include <functional>

#include "schemas/t2mx_model_generated.h"

namespace t2mx::model {

// `module` and `path` are valid only during the call.
using TensorVisitor =
    std::function<void(const char* module, const char* path, const fb::Tensor& tensor)>;

// `model` must have passed verification (absent optional tensors are skipped).
void for_each_tensor(const fb::Model& model, const TensorVisitor& visit);

}  // namespace t2mx::model
