// Helpers the stages share for reading a packed dataset: which samples a stage may use, their
// modality bits, a modality's feature rows and statistics, and a crop of frames copied into a
// tensor. Borrowed views only: the PackedDataset must outlive every pointer returned here.
#pragma once

#include <cstddef>
#include <vector>

#include <torch/torch.h>

#include "training/data/packed/packed_dataset.h"
#include "training/models/model_config.h"
#include "training/train/batch_sampler.h"

namespace t2mx::train {

bool has_modality(const data::PackedSampleView& sample, models::Modality modality);
const float* modality_rows(const data::PackedSampleView& sample, models::Modality modality);
const data::ModalityStats& modality_stats(const data::NormalizationStats& stats,
                                          models::Modality modality);
std::size_t modality_dim(const data::PackedHeader& header, models::Modality modality);
ModalityBits modality_bits(const data::ModalitySet& set);

// Samples of `split` that carry `modality`, are high-quality when `high_quality_only`, and
// have at least `min_frames` frames, in index order.
std::vector<std::size_t> select_samples(const data::PackedDataset& dataset, data::Split split,
                                        models::Modality modality, bool high_quality_only,
                                        int min_frames);

// (frames, dim) float tensor copied from rows [begin, begin + frames) of a modality.
torch::Tensor copy_frames(const float* rows, std::size_t dim, int begin, int frames);

}  // namespace t2mx::train
