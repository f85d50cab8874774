// A trained VQ-VAE expert loaded frozen (eval mode) from a run folder, with the feature
// statistics saved beside it, and the tokens it gives a packed sample's whole motion: what the
// GPT stage trains on, and what the converter's accuracy report decodes validation motions with.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "runtime/core/result.h"
#include "training/data/packed/packed_dataset.h"
#include "training/models/model_config.h"
#include "training/models/vq_vae.h"
#include "training/train/feature_normalizer.h"

namespace t2mx::train {

struct FrozenExpert {
  models::VqVae model{nullptr};
  FeatureNormalizer normalizer{nullptr};
};

// RUN_DIR/vq_<modality>.ckpt, or kNotFound naming the command that writes it.
Result<std::string> expert_checkpoint(const std::string& run_dir, models::Modality modality);

// RUN_DIR/vq_<modality>.ckpt with `config` (the expert's architecture) and `feature_dim`
// features. Errors: kNotFound naming the command that writes a missing checkpoint, the
// checkpoint's own (a mismatched architecture names the tensor).
Result<FrozenExpert> load_frozen_expert(const std::string& run_dir, const models::VqConfig& config,
                                        models::Modality modality, int feature_dim);

// The expert's codes for `sample`'s whole motion of `modality` (`dim` features per frame), cut
// to a multiple of `unit` frames (2^down_t); empty when shorter than one unit.
std::vector<std::int64_t> encode_sample(FrozenExpert& expert, const data::PackedSampleView& sample,
                                        models::Modality modality, std::size_t dim, int unit);

}  // namespace t2mx::train
