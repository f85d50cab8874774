// The packed dataset file (`.t2mxdata`): every sample's features, texts, masks and labels in one
// memory-mapped file with an index, so training reads a sample with a few pointer additions and
// the file never has to fit in RAM (the paper's data is ~33 GB of features). Written by
// PackedDatasetWriter (temp files + rename, so a reader never sees half a file), read by
// PackedDataset (platform::MappedFile, verified on open).
//
// All integers little-endian; all offsets are u64 byte offsets from the start of the file, so
// files past 4 GiB work. Sections start on 64-byte boundaries, in this order:
//
//   header    256 bytes (PackedHeader)
//   index     num_samples x 64 bytes (PackedIndexRecord)
//   labels    num_labels x 16 bytes (PackedLabelRecord), each sample's labels contiguous
//   strings   UTF-8 strings, each NUL-terminated; per sample, at its strings_offset:
//             id, source, num_texts texts, then the names of its num_labels labels
//   stats     normalisation statistics (PackedStatsLayout): for body, hand, face in turn a u64
//             count of frames measured, then dim f32 means, then dim f32 standard deviations
//             (population std, no floor: consumers add their epsilon). Computed over the train
//             split's frames of samples that have the modality (all frames if no train frame).
//   body      body_rows x 260 f32 (runtime/motion/feature_layout.h), 30 fps feature frames
//   hand      hand_rows x 180 f32
//   face      face_rows x 56 f32
//
// A sample has rows in a modality's block only when it truly has that modality (its mask bit);
// its rows there are contiguous: [row, row + num_frames). HumanML3D samples (form 1) have body
// rows whose rotation block is HumanML3D's IK (motion_sample.h).
//
// Version history: 1 = the first layout (PackedLabelRecord's last 4 bytes reserved, zero);
// 2 = this layout: those bytes are the label's intensity (f32). Readers accept only
// kPackedVersion: a version-1 file must be packed again.
#pragma once

#include <cstdint>

namespace t2mx::data {

inline constexpr char kPackedMagic[8] = {'T', '2', 'M', 'X', 'P', 'A', 'C', 'K'};
inline constexpr std::uint32_t kPackedVersion = 2;
inline constexpr std::uint32_t kPackedHeaderSize = 256;
inline constexpr std::uint64_t kPackedAlignment = 64;
inline constexpr std::uint64_t kNoRows = ~std::uint64_t{0};  // modality absent

enum PackedSection : int {
  kSectionIndex = 0,
  kSectionLabels,
  kSectionStrings,
  kSectionStats,
  kSectionBody,
  kSectionHand,
  kSectionFace,
  kNumPackedSections,
};

// Field names for messages ("section[body]").
inline constexpr const char* kPackedSectionNames[kNumPackedSections] = {
    "index", "labels", "strings", "stats", "body", "hand", "face"};

struct PackedSectionRange {
  std::uint64_t offset;
  std::uint64_t size;
};

// Modality mask bits of PackedIndexRecord::modalities.
inline constexpr std::uint8_t kMaskBody = 1;
inline constexpr std::uint8_t kMaskHand = 2;
inline constexpr std::uint8_t kMaskFace = 4;

struct PackedHeader {
  char magic[8];              // kPackedMagic
  std::uint32_t version;      // kPackedVersion
  std::uint32_t header_size;  // kPackedHeaderSize
  std::uint64_t file_size;    // the whole file, bytes
  std::uint64_t num_samples;
  std::uint64_t num_labels;
  std::uint32_t body_dim;    // 260
  std::uint32_t hand_dim;    // 180
  std::uint32_t face_dim;    // 56
  std::uint32_t fps;         // 30
  std::uint64_t split_seed;  // the seed the 80/10/10 split was drawn with
  PackedSectionRange sections[kNumPackedSections];
  std::uint64_t body_rows;
  std::uint64_t hand_rows;
  std::uint64_t face_rows;
  std::uint32_t header_crc32;  // zlib CRC-32 of bytes [0, offsetof(header_crc32))
  std::uint8_t reserved[52];   // zero
};
static_assert(sizeof(PackedHeader) == kPackedHeaderSize, "PackedHeader must be 256 bytes");

struct PackedIndexRecord {
  std::uint64_t body_row;    // first row in the body block, or kNoRows
  std::uint64_t hand_row;    // or kNoRows
  std::uint64_t face_row;    // or kNoRows
  std::uint32_t num_frames;  // feature frames (rows per present modality), >= 1
  std::uint8_t modalities;   // kMask* bits, at least one
  std::uint8_t form;         // MotionForm
  std::uint8_t quality;      // Quality
  std::uint8_t split;        // Split (train/val/test after writing)
  std::uint8_t mirrored;     // 0 or 1
  std::uint8_t reserved[3];  // zero
  std::uint32_t num_texts;
  std::uint64_t strings_offset;  // within the strings section
  std::uint32_t strings_size;    // bytes of this sample's strings, NULs included
  std::uint32_t first_label;     // index into the labels section
  std::uint32_t num_labels;
  std::uint32_t motion_frames;  // frames of the 30 fps motion the features came from
};
static_assert(sizeof(PackedIndexRecord) == 64, "PackedIndexRecord must be 64 bytes");

struct PackedLabelRecord {
  std::uint8_t track;         // LabelTrack
  std::uint8_t reserved[3];   // zero
  std::uint32_t begin_frame;  // [begin, end) in motion frames (30 fps), end <= motion_frames
  std::uint32_t end_frame;
  float intensity;  // LabelSpan::intensity, in [0, 1] (version 2)
};
static_assert(sizeof(PackedLabelRecord) == 16, "PackedLabelRecord must be 16 bytes");

// Size of the stats section for the three modalities.
inline constexpr std::uint64_t packed_stats_size(std::uint32_t body, std::uint32_t hand,
                                                 std::uint32_t face) {
  return 3 * sizeof(std::uint64_t) + 2 * sizeof(float) * (std::uint64_t{body} + hand + face);
}

}  // namespace t2mx::data
