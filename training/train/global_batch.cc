// The global batch's rows for a loss over the whole batch (see global_batch.h).
#include "training/train/global_batch.h"

namespace t2mx::train {

Status check_batch_split(int batch, int world, bool have_collective) {
  if (world >= 1 && batch % world == 0 && (world == 1 || have_collective)) {
    return Status::success();
  }
  return Status::error(StatusCode::kInvalidArgument,
                       "optim.batch_size %d is not a multiple of --world-size %d (each rank "
                       "trains on an equal slice of the batch)",
                       batch, world);
}

torch::Tensor global_rows_with_local_gradient(const models::BatchCollective* collective,
                                              const torch::Tensor& local,
                                              const models::BatchRows& rows) {
  if (collective == nullptr || rows.whole() || !local.defined()) return local;
  const torch::Tensor gathered = collective->gather_rows(local.detach());
  torch::Tensor own = local;
  if (local.requires_grad()) {
    own = local.clone();  // a node of its own to hook, the same values
    const double world = static_cast<double>(rows.global / rows.count);
    own.register_hook([world](torch::Tensor gradient) { return gradient * world; });
  }
  return torch::cat({gathered.slice(0, 0, rows.first), own,
                     gathered.slice(0, rows.first + rows.count, rows.global)});
}

}  // namespace t2mx::train
