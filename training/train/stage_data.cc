// Shared packed-dataset helpers of the stages (see stage_data.h).
#include "training/train/stage_data.h"

#include <cstring>

namespace t2mx::train {

bool has_modality(const data::PackedSampleView& sample, models::Modality modality) {
  switch (modality) {
    case models::Modality::kBody:
      return sample.modalities.body && sample.body != nullptr;
    case models::Modality::kHand:
      return sample.modalities.hand && sample.hand != nullptr;
    case models::Modality::kFace:
      return sample.modalities.face && sample.face != nullptr;
  }
  return false;
}

const float* modality_rows(const data::PackedSampleView& sample, models::Modality modality) {
  switch (modality) {
    case models::Modality::kBody:
      return sample.body;
    case models::Modality::kHand:
      return sample.hand;
    case models::Modality::kFace:
      return sample.face;
  }
  return nullptr;
}

const data::ModalityStats& modality_stats(const data::NormalizationStats& stats,
                                          models::Modality modality) {
  switch (modality) {
    case models::Modality::kHand:
      return stats.hand;
    case models::Modality::kFace:
      return stats.face;
    case models::Modality::kBody:
      break;
  }
  return stats.body;
}

std::size_t modality_dim(const data::PackedHeader& header, models::Modality modality) {
  switch (modality) {
    case models::Modality::kHand:
      return header.hand_dim;
    case models::Modality::kFace:
      return header.face_dim;
    case models::Modality::kBody:
      break;
  }
  return header.body_dim;
}

ModalityBits modality_bits(const data::ModalitySet& set) {
  return static_cast<ModalityBits>((set.body ? kBodyBit : 0) | (set.hand ? kHandBit : 0) |
                                   (set.face ? kFaceBit : 0));
}

std::vector<std::size_t> select_samples(const data::PackedDataset& dataset, data::Split split,
                                        models::Modality modality, bool high_quality_only,
                                        int min_frames) {
  std::vector<std::size_t> selected;
  for (std::size_t i = 0; i < dataset.num_samples(); ++i) {
    const data::PackedSampleView sample = dataset.sample(i);
    if (sample.split != split || !has_modality(sample, modality)) continue;
    if (high_quality_only && sample.quality != data::Quality::kHigh) continue;
    if (sample.num_frames < min_frames) continue;
    selected.push_back(i);
  }
  return selected;
}

torch::Tensor copy_frames(const float* rows, std::size_t dim, int begin, int frames) {
  torch::Tensor out = torch::empty({frames, static_cast<std::int64_t>(dim)});
  std::memcpy(out.data_ptr<float>(), rows + static_cast<std::size_t>(begin) * dim,
              sizeof(float) * dim * static_cast<std::size_t>(frames));
  return out;
}

}  // namespace t2mx::train
