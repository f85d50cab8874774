// Frozen experts (see frozen_expert.h).
#include "training/train/frozen_expert.h"

#include <filesystem>

#include "training/train/checkpoint.h"
#include "training/train/stage_data.h"

namespace t2mx::train {

Result<std::string> expert_checkpoint(const std::string& run_dir, models::Modality modality) {
  const std::string name = models::modality_name(modality);
  const std::string path = run_dir + "/vq_" + name + ".ckpt";
  if (!std::filesystem::exists(path)) {
    return Status::error(StatusCode::kNotFound,
                         "%s is missing: run t2mx-train vq --modality %s first", path.c_str(),
                         name.c_str());
  }
  return path;
}

Result<FrozenExpert> load_frozen_expert(const std::string& run_dir, const models::VqConfig& config,
                                        models::Modality modality, int feature_dim) {
  const std::string name = models::modality_name(modality);
  T2MX_ASSIGN_OR_RETURN(const std::string path, expert_checkpoint(run_dir, modality));
  FrozenExpert expert;
  expert.model = models::VqVae(config);
  expert.normalizer = FeatureNormalizer(feature_dim);
  CheckpointParts parts;
  parts.modules = {{"vq_" + name, expert.model.ptr().get()},
                   {"norm_" + name, expert.normalizer.ptr().get()}};
  parts.torch_cpu_generator = false;  // a caller's own generator stays as seeded
  T2MX_ASSIGN_OR_RETURN(const CheckpointMeta meta, load_checkpoint(path, parts, "vq_" + name));
  (void)meta;
  expert.model->eval();
  return expert;
}

std::vector<std::int64_t> encode_sample(FrozenExpert& expert, const data::PackedSampleView& sample,
                                        models::Modality modality, std::size_t dim, int unit) {
  const int frames = sample.num_frames / unit * unit;
  if (frames == 0) return {};
  const torch::Tensor motion = copy_frames(modality_rows(sample, modality), dim, 0, frames);
  const torch::Tensor codes =
      expert.model->encode(expert.normalizer->normalize(motion).unsqueeze(0)).squeeze(0);
  return std::vector<std::int64_t>(codes.data_ptr<std::int64_t>(),
                                   codes.data_ptr<std::int64_t>() + codes.numel());
}

}  // namespace t2mx::train
