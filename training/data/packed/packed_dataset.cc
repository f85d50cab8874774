// Packed dataset reader and verifier (see packed_dataset.h).
#include "training/data/packed/packed_dataset.h"

#include <zlib.h>

#include <cstdarg>
#include <cstddef>
#include <cstdio>
#include <cstring>

#include "runtime/motion/feature_layout.h"

namespace t2mx::data {
namespace {

template <typename T>
T load(const std::uint8_t* p) {
  T value;
  std::memcpy(&value, p, sizeof(T));
  return value;
}

Status bad(const char* format, ...) __attribute__((format(printf, 1, 2)));
Status bad(const char* format, ...) {
  char message[200];
  va_list args;
  va_start(args, format);
  std::vsnprintf(message, sizeof(message), format, args);
  va_end(args);
  return Status::error(StatusCode::kInvalidFile, "packed dataset: %s", message);
}

bool row_range_ok(std::uint64_t row, std::uint64_t frames, std::uint64_t rows) {
  return row <= rows && frames <= rows - row;
}

}  // namespace

Status verify_packed_bytes(const std::uint8_t* bytes, std::size_t size) {
  if (size < kPackedHeaderSize) {
    return bad("file is %zu bytes, shorter than the %u-byte header", size, kPackedHeaderSize);
  }
  const PackedHeader h = load<PackedHeader>(bytes);
  if (std::memcmp(h.magic, kPackedMagic, sizeof(kPackedMagic)) != 0) {
    return bad("header.magic is not T2MXPACK");
  }
  if (h.version != kPackedVersion) {
    return Status::error(
        StatusCode::kUnsupportedVersion,
        "packed dataset: header.version %u, this build reads only %u (version 2 added "
        "label intensity; pack older files again)",
        h.version, kPackedVersion);
  }
  if (h.header_size != kPackedHeaderSize) return bad("header.header_size is %u", h.header_size);
  const std::uint32_t crc = static_cast<std::uint32_t>(
      crc32(0L, bytes, static_cast<uInt>(offsetof(PackedHeader, header_crc32))));
  if (crc != h.header_crc32) return bad("header.header_crc32 does not match the header");
  if (h.file_size != size) {
    return bad("header.file_size is %llu but the file has %zu bytes",
               static_cast<unsigned long long>(h.file_size), size);
  }
  if (h.body_dim != motion::kBodyFeatureDim || h.hand_dim != motion::kHandFeatureDim ||
      h.face_dim != motion::kFaceFeatureDim) {
    return bad("header dims (%u, %u, %u) are not (260, 180, 56)", h.body_dim, h.hand_dim,
               h.face_dim);
  }
  if (h.fps != 30) return bad("header.fps is %u, want 30", h.fps);
  std::uint64_t previous_end = kPackedHeaderSize;
  for (int s = 0; s < kNumPackedSections; ++s) {
    const PackedSectionRange& r = h.sections[s];
    if (r.offset % kPackedAlignment != 0 || r.offset < previous_end || r.offset > size ||
        r.size > size - r.offset) {
      return bad(
          "section[%s] (offset %llu, size %llu) is misaligned, overlaps or is out of "
          "the file",
          kPackedSectionNames[s], static_cast<unsigned long long>(r.offset),
          static_cast<unsigned long long>(r.size));
    }
    previous_end = r.offset + r.size;
  }
  if (h.num_samples > h.sections[kSectionIndex].size / sizeof(PackedIndexRecord) ||
      h.sections[kSectionIndex].size != h.num_samples * sizeof(PackedIndexRecord)) {
    return bad("section[index] size does not hold header.num_samples %llu records",
               static_cast<unsigned long long>(h.num_samples));
  }
  if (h.num_labels > h.sections[kSectionLabels].size / sizeof(PackedLabelRecord) ||
      h.sections[kSectionLabels].size != h.num_labels * sizeof(PackedLabelRecord)) {
    return bad("section[labels] size does not hold header.num_labels %llu records",
               static_cast<unsigned long long>(h.num_labels));
  }
  if (h.sections[kSectionStats].size != packed_stats_size(h.body_dim, h.hand_dim, h.face_dim)) {
    return bad("section[stats] has %llu bytes",
               static_cast<unsigned long long>(h.sections[kSectionStats].size));
  }
  const struct {
    int section;
    std::uint64_t rows;
    std::uint32_t dim;
    const char* name;
  } blocks[] = {{kSectionBody, h.body_rows, h.body_dim, "body_rows"},
                {kSectionHand, h.hand_rows, h.hand_dim, "hand_rows"},
                {kSectionFace, h.face_rows, h.face_dim, "face_rows"}};
  for (const auto& b : blocks) {
    const std::uint64_t row_bytes = std::uint64_t{b.dim} * sizeof(float);
    if (b.rows > h.sections[b.section].size / row_bytes ||
        h.sections[b.section].size != b.rows * row_bytes) {
      return bad("header.%s (%llu) does not match section[%s]", b.name,
                 static_cast<unsigned long long>(b.rows), kPackedSectionNames[b.section]);
    }
  }

  const std::uint8_t* index = bytes + h.sections[kSectionIndex].offset;
  const std::uint8_t* labels = bytes + h.sections[kSectionLabels].offset;
  const char* strings = reinterpret_cast<const char*>(bytes + h.sections[kSectionStrings].offset);
  const std::uint64_t strings_size = h.sections[kSectionStrings].size;
  for (std::uint64_t i = 0; i < h.num_samples; ++i) {
    const PackedIndexRecord r = load<PackedIndexRecord>(index + i * sizeof(PackedIndexRecord));
    const unsigned long long n = static_cast<unsigned long long>(i);
    if (r.num_frames == 0) return bad("sample[%llu].num_frames is 0", n);
    if (r.modalities == 0 || (r.modalities & ~(kMaskBody | kMaskHand | kMaskFace)) != 0) {
      return bad("sample[%llu].modalities is 0x%x", n, r.modalities);
    }
    const struct {
      std::uint8_t bit;
      std::uint64_t row;
      std::uint64_t rows;
      const char* name;
    } rows[] = {{kMaskBody, r.body_row, h.body_rows, "body_row"},
                {kMaskHand, r.hand_row, h.hand_rows, "hand_row"},
                {kMaskFace, r.face_row, h.face_rows, "face_row"}};
    for (const auto& m : rows) {
      const bool present = (r.modalities & m.bit) != 0;
      if (present ? !row_range_ok(m.row, r.num_frames, m.rows) : m.row != kNoRows) {
        return bad(
            "sample[%llu].%s %llu (%u frames) is outside its block or disagrees with "
            "the mask",
            n, m.name, static_cast<unsigned long long>(m.row), r.num_frames);
      }
    }
    if (r.form > 1) return bad("sample[%llu].form is %u", n, r.form);
    if (r.form == 1 && r.modalities != kMaskBody) {
      return bad("sample[%llu].modalities: a humanml3d_body sample must be body only", n);
    }
    if (r.quality > 1) return bad("sample[%llu].quality is %u", n, r.quality);
    if (r.split > 3) return bad("sample[%llu].split is %u", n, r.split);
    if (r.mirrored > 1) return bad("sample[%llu].mirrored is %u", n, r.mirrored);
    if (r.motion_frames < r.num_frames) {
      return bad("sample[%llu].motion_frames %u < num_frames %u", n, r.motion_frames, r.num_frames);
    }
    if (r.strings_offset > strings_size || r.strings_size > strings_size - r.strings_offset ||
        r.strings_size == 0) {
      return bad("sample[%llu].strings_offset/strings_size is outside section[strings]", n);
    }
    const std::uint64_t want = 2ull + r.num_texts + r.num_labels;
    std::uint64_t nuls = 0;
    for (std::uint32_t k = 0; k < r.strings_size; ++k) nuls += strings[r.strings_offset + k] == 0;
    if (nuls != want || strings[r.strings_offset + r.strings_size - 1] != 0) {
      return bad(
          "sample[%llu].strings_size holds %llu strings, want id, source, %u texts and "
          "%u labels",
          n, static_cast<unsigned long long>(nuls), r.num_texts, r.num_labels);
    }
    if (r.first_label > h.num_labels || r.num_labels > h.num_labels - r.first_label) {
      return bad("sample[%llu].first_label/num_labels is outside section[labels]", n);
    }
    for (std::uint32_t k = 0; k < r.num_labels; ++k) {
      const PackedLabelRecord l =
          load<PackedLabelRecord>(labels + (r.first_label + k) * sizeof(PackedLabelRecord));
      if (l.track > 2) return bad("sample[%llu].label[%u].track is %u", n, k, l.track);
      if (l.end_frame <= l.begin_frame || l.end_frame > r.motion_frames) {
        return bad("sample[%llu].label[%u] spans [%u, %u), outside %u frames", n, k, l.begin_frame,
                   l.end_frame, r.motion_frames);
      }
      if (!(l.intensity >= 0.0f && l.intensity <= 1.0f)) {
        return bad("sample[%llu].label[%u].intensity is %g, want [0, 1]", n, k,
                   static_cast<double>(l.intensity));
      }
    }
  }
  return Status::success();
}

PackedDataset::PackedDataset(platform::MappedFile file, const PackedHeader& header)
    : file_(std::move(file)), header_(header) {}

Result<PackedDataset> PackedDataset::open(const std::string& path) {
  T2MX_ASSIGN_OR_RETURN(platform::MappedFile file, platform::MappedFile::open(path.c_str()));
  Status verified = verify_packed_bytes(file.data(), file.size());
  if (!verified.is_ok()) return verified.with_context("%s", path.c_str());
  const PackedHeader header = load<PackedHeader>(file.data());
  PackedDataset dataset(std::move(file), header);
  const std::uint8_t* p = dataset.file_.data() + header.sections[kSectionStats].offset;
  for (ModalityStats* m : {&dataset.stats_.body, &dataset.stats_.hand, &dataset.stats_.face}) {
    const std::uint32_t dim = m == &dataset.stats_.body   ? header.body_dim
                              : m == &dataset.stats_.hand ? header.hand_dim
                                                          : header.face_dim;
    m->frames = load<std::uint64_t>(p);
    p += sizeof(std::uint64_t);
    m->mean.resize(dim);
    m->std.resize(dim);
    std::memcpy(m->mean.data(), p, dim * sizeof(float));
    p += dim * sizeof(float);
    std::memcpy(m->std.data(), p, dim * sizeof(float));
    p += dim * sizeof(float);
  }
  return dataset;
}

PackedSampleView PackedDataset::sample(std::size_t index) const {
  const std::uint8_t* base = file_.data();
  const PackedIndexRecord r = load<PackedIndexRecord>(
      base + header_.sections[kSectionIndex].offset + index * sizeof(PackedIndexRecord));
  PackedSampleView v;
  const char* s = reinterpret_cast<const char*>(base + header_.sections[kSectionStrings].offset) +
                  r.strings_offset;
  auto next = [&s]() {
    std::string_view out(s);
    s += out.size() + 1;
    return out;
  };
  v.id = next();
  v.source = next();
  for (std::uint32_t k = 0; k < r.num_texts; ++k) v.texts.push_back(next());
  for (std::uint32_t k = 0; k < r.num_labels; ++k) {
    const PackedLabelRecord l =
        load<PackedLabelRecord>(base + header_.sections[kSectionLabels].offset +
                                (r.first_label + k) * sizeof(PackedLabelRecord));
    v.labels.push_back({static_cast<LabelTrack>(l.track), next(), static_cast<int>(l.begin_frame),
                        static_cast<int>(l.end_frame), l.intensity});
  }
  v.modalities.body = (r.modalities & kMaskBody) != 0;
  v.modalities.hand = (r.modalities & kMaskHand) != 0;
  v.modalities.face = (r.modalities & kMaskFace) != 0;
  v.form = static_cast<MotionForm>(r.form);
  v.quality = static_cast<Quality>(r.quality);
  v.split = static_cast<Split>(r.split);
  v.mirrored = r.mirrored != 0;
  v.num_frames = static_cast<int>(r.num_frames);
  v.motion_frames = static_cast<int>(r.motion_frames);
  auto rows = [&](int section, std::uint64_t row, std::uint32_t dim) -> const float* {
    if (row == kNoRows) return nullptr;
    return reinterpret_cast<const float*>(base + header_.sections[section].offset) + row * dim;
  };
  v.body = rows(kSectionBody, r.body_row, header_.body_dim);
  v.hand = rows(kSectionHand, r.hand_row, header_.hand_dim);
  v.face = rows(kSectionFace, r.face_row, header_.face_dim);
  return v;
}

}  // namespace t2mx::data
