// Writing a packed dataset file (packed_format.h) without holding the features in memory:
// each added sample's features go straight to three scratch files (one per modality block)
// beside the output, unlinked as soon as they are made (they have no name: concurrent writers
// never share one and a killed writer leaves nothing); only the small metadata (index,
// strings, labels) stays in RAM. finish() assigns the seeded 80/10/10 split (split.h;
// HumanML3D's official splits kept), computes the normalisation statistics over the train
// split in one pass over the blocks, and writes the file through platform/atomic_file.h (a
// per-process temporary renamed onto `path`), so `path` is either the old file or a complete
// new one. Errors name `path`, never a temporary.
//
// Ownership: the writer borrows `canonical` (it must outlive the writer).
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "runtime/core/result.h"
#include "runtime/motion/skeleton.h"
#include "training/data/motion_sample.h"
#include "training/data/packed/packed_format.h"

namespace t2mx::data {

class PackedDatasetWriter {
 public:
  // Errors: kIoError naming `path` when its folder takes no scratch file.
  static Result<std::unique_ptr<PackedDatasetWriter>> create(const std::string& path,
                                                             const motion::Skeleton* canonical);
  ~PackedDatasetWriter();
  PackedDatasetWriter(const PackedDatasetWriter&) = delete;
  PackedDatasetWriter& operator=(const PackedDatasetWriter&) = delete;

  // Validates the sample (validate_sample), computes its features (runtime/motion's
  // encode_features on the canonical skeleton for SMPL-X; HumanML3D's body rows as they are)
  // and appends them. Only the modalities the sample truly has are stored. Errors name the
  // sample's id; nothing is appended on error.
  Status add(const MotionSample& sample);

  std::size_t num_samples() const { return records_.size(); }

  // Assigns splits with `seed`, writes and renames. The writer is done afterwards (add fails).
  Status finish(std::uint64_t seed);

 private:
  PackedDatasetWriter(std::string path, const motion::Skeleton* canonical);
  Status append_rows(int block, const float* rows, std::uint64_t count);
  void remove_temp_files();

  std::string path_;
  const motion::Skeleton* canonical_;
  std::FILE* blocks_[3] = {nullptr, nullptr, nullptr};
  std::string block_paths_[3];  // "<path> (body block)": how messages name the blocks
  std::uint64_t block_rows_[3] = {0, 0, 0};
  std::vector<PackedIndexRecord> records_;
  std::vector<std::string> split_keys_;  // "source/id", what the split groups by
  std::vector<PackedLabelRecord> labels_;
  std::string strings_;
  bool finished_ = false;
};

}  // namespace t2mx::data
