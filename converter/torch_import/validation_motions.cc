// Validation motions through a run's experts (see validation_motions.h).
#include "converter/torch_import/validation_motions.h"

#include <torch/torch.h>

#include "training/models/model_config.h"
#include "training/train/checkpoint.h"
#include "training/train/frozen_expert.h"
#include "training/train/stage_data.h"

namespace t2mx::converter {

Result<ValidationMotions> validation_motions(const std::string& run_dir,
                                             const std::string& data_path, int limit) {
  T2MX_ASSIGN_OR_RETURN(data::PackedDataset dataset, data::PackedDataset::open(data_path));
  torch::NoGradGuard no_grad;
  const models::Modality parts[3] = {models::Modality::kBody, models::Modality::kHand,
                                     models::Modality::kFace};
  train::FrozenExpert experts[3];
  int units[3] = {0, 0, 0};
  std::size_t dims[3] = {0, 0, 0};
  for (int p = 0; p < 3; ++p) {
    Result<std::string> path = train::expert_checkpoint(run_dir, parts[p]);
    if (!path.ok()) {
      if (p == 0) return path.status();
      continue;  // a body-only run
    }
    T2MX_ASSIGN_OR_RETURN(const train::CheckpointMeta meta, train::read_checkpoint_meta(*path));
    Result<models::ModelConfig> config = models::config_from_text(meta.config_text);
    if (!config.ok()) return config.status().with_context("%s: its config", path->c_str());
    const models::VqConfig& v = config->vq(parts[p]);
    dims[p] = train::modality_dim(dataset.header(), parts[p]);
    if (dims[p] != static_cast<std::size_t>(v.input_dim)) {
      return Status::error(
          StatusCode::kInvalidArgument, "%s: %zu %s features per frame, but %s was trained on %d",
          data_path.c_str(), dims[p], models::modality_name(parts[p]), path->c_str(), v.input_dim);
    }
    T2MX_ASSIGN_OR_RETURN(
        experts[p], train::load_frozen_expert(run_dir, v, parts[p], static_cast<int>(dims[p])));
    units[p] = 1 << v.down_t;
  }
  ValidationMotions out;
  for (std::size_t i = 0; i < dataset.num_samples() && static_cast<int>(out.motions.size()) < limit;
       ++i) {
    const data::PackedSampleView sample = dataset.sample(i);
    if (sample.split != data::Split::kVal || !train::has_modality(sample, parts[0])) continue;
    std::array<std::vector<int>, 3> motion;
    for (int p = 0; p < 3; ++p) {
      if (!experts[p].model || !train::has_modality(sample, parts[p])) continue;
      const std::vector<std::int64_t> codes =
          train::encode_sample(experts[p], sample, parts[p], dims[p], units[p]);
      motion[static_cast<std::size_t>(p)].assign(codes.begin(), codes.end());
    }
    if (motion[0].empty()) continue;  // shorter than one token
    out.motions.push_back(std::move(motion));
  }
  if (out.motions.empty()) {
    return Status::error(StatusCode::kInvalidArgument,
                         "%s: no body-bearing motion in its validation split", data_path.c_str());
  }
  out.source = std::to_string(out.motions.size()) + " validation motions of " + data_path;
  return out;
}

}  // namespace t2mx::converter
