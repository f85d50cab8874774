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
  return global_rows_with_local_gradient(collective, std::vector<torch::Tensor>{local}, rows)[0];
}

std::vector<torch::Tensor> global_rows_with_local_gradient(
    const models::BatchCollective* collective, const std::vector<torch::Tensor>& locals,
    const models::BatchRows& rows) {
  if (collective == nullptr || rows.whole()) return locals;
  // This rank's rows of every defined tensor side by side: [count][sum of row sizes].
  std::vector<torch::Tensor> flat;
  for (const torch::Tensor& t : locals) {
    if (t.defined()) flat.push_back(t.detach().reshape({rows.count, -1}));
  }
  if (flat.empty()) return locals;
  const torch::Tensor gathered = collective->gather_rows(torch::cat(flat, 1));
  const double world = static_cast<double>(rows.global / rows.count);
  std::vector<torch::Tensor> global;
  std::int64_t column = 0;
  for (const torch::Tensor& local : locals) {
    if (!local.defined()) {
      global.push_back(local);
      continue;
    }
    const std::int64_t width = local.numel() / rows.count;
    std::vector<std::int64_t> shape = local.sizes().vec();
    shape[0] = rows.global;
    const torch::Tensor others = gathered.slice(1, column, column + width).reshape(shape);
    column += width;
    torch::Tensor own = local;
    if (local.requires_grad()) {
      own = local.clone();  // a node of its own to hook, the same values
      own.register_hook([world](torch::Tensor gradient) { return gradient * world; });
    }
    global.push_back(torch::cat({others.slice(0, 0, rows.first), own,
                                 others.slice(0, rows.first + rows.count, rows.global)}));
  }
  return global;
}

}  // namespace t2mx::train
