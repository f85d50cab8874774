// Dropout with the global batch's mask (see row_dropout.h).
#include "training/models/row_dropout.h"

namespace t2mx::models {

torch::Tensor RowDropoutImpl::forward(const torch::Tensor& x) {
  if (!is_training() || p_ == 0.0 || x.numel() == 0) return x;
  torch::Tensor noise;
  if (rows_ == nullptr || rows_->whole()) {
    noise = torch::empty_like(x);
    noise.bernoulli_(1.0 - p_);
  } else {
    TORCH_CHECK(x.size(0) == rows_->count, "RowDropout: ", x.size(0), " rows, expected ",
                rows_->count);
    std::vector<std::int64_t> shape = x.sizes().vec();
    shape[0] = rows_->global;
    noise = torch::empty(shape, x.options());
    noise.bernoulli_(1.0 - p_);
    noise = noise.slice(0, rows_->first, rows_->first + rows_->count);
  }
  noise.div_(1.0 - p_);
  return x * noise;
}

void set_dropout_rows(torch::nn::Module& module, const BatchRows* rows) {
  module.apply([rows](torch::nn::Module& m) {
    if (auto* dropout = m.as<RowDropoutImpl>()) dropout->set_rows(rows);
  });
}

}  // namespace t2mx::models
