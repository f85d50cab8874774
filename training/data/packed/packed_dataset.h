// Reading a packed dataset file (packed_format.h): maps it read-only with platform::MappedFile,
// verifies the header, every section range and every index record on open (a bad file is a
// Status naming the field, e.g. "sample[12].hand_row"), and hands out views into the mapping.
// Feature bytes are not copied or checksummed on open, so opening a file of tens of GB costs
// one pass over its index only.
//
// Ownership: PackedDataset owns the mapping; every view and pointer it returns borrows it and
// is valid as long as the PackedDataset lives (move keeps them valid: the mapping does not move).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "platform/file_mapping.h"
#include "runtime/core/result.h"
#include "training/data/motion_sample.h"
#include "training/data/packed/packed_format.h"
#include "training/data/preprocess/normalization_stats.h"

namespace t2mx::data {

struct PackedLabelView {
  LabelTrack track;
  std::string_view label;
  int begin_frame;
  int end_frame;
  float intensity;  // LabelSpan::intensity
};

// One sample, borrowed from the mapping.
struct PackedSampleView {
  std::string_view id;
  std::string_view source;
  std::vector<std::string_view> texts;
  std::vector<PackedLabelView> labels;
  ModalitySet modalities;
  MotionForm form;
  Quality quality;
  Split split;
  bool mirrored;
  int num_frames;     // feature frames
  int motion_frames;  // frames of the 30 fps motion
  // num_frames x dim rows, or null when the modality is absent.
  const float* body;
  const float* hand;
  const float* face;
};

class PackedDataset {
 public:
  // Opens and verifies `path`. Errors: MappedFile's, kInvalidFile naming the field at fault,
  // kUnsupportedVersion for another version.
  static Result<PackedDataset> open(const std::string& path);

  std::size_t num_samples() const { return static_cast<std::size_t>(header_.num_samples); }
  const PackedHeader& header() const { return header_; }
  // `index` < num_samples() (not checked).
  PackedSampleView sample(std::size_t index) const;
  // The stats section, copied out at open.
  const NormalizationStats& stats() const { return stats_; }

 private:
  PackedDataset(platform::MappedFile file, const PackedHeader& header);
  Status verify();

  platform::MappedFile file_;
  PackedHeader header_;
  NormalizationStats stats_;
};

// Verifies an in-memory image of a packed file (what open() checks), for tests and tools.
Status verify_packed_bytes(const std::uint8_t* bytes, std::size_t size);

}  // namespace t2mx::data
