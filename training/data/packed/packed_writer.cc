// Packed dataset writer (see packed_writer.h).
#include "training/data/packed/packed_writer.h"

#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <limits>

#include "platform/atomic_file.h"
#include "platform/file_mapping.h"
#include "runtime/motion/feature_encoder.h"
#include "training/data/preprocess/normalization_stats.h"
#include "training/data/preprocess/split.h"

namespace t2mx::data {
namespace {

constexpr int kDims[3] = {motion::kBodyFeatureDim, motion::kHandFeatureDim,
                          motion::kFaceFeatureDim};
constexpr const char* kBlockNames[3] = {"body", "hand", "face"};

std::uint64_t align_up(std::uint64_t x) {
  return (x + kPackedAlignment - 1) / kPackedAlignment * kPackedAlignment;
}

Status write_bytes(std::FILE* f, const void* data, std::size_t size, const std::string& path) {
  if (size != 0 && std::fwrite(data, 1, size, f) != size) {
    return Status::error(StatusCode::kIoError, "%s: write failed: %s", path.c_str(),
                         std::strerror(errno));
  }
  return Status::success();
}

}  // namespace

PackedDatasetWriter::PackedDatasetWriter(std::string path, const motion::Skeleton* canonical)
    : path_(std::move(path)), canonical_(canonical) {}

PackedDatasetWriter::~PackedDatasetWriter() {
  remove_temp_files();
}

void PackedDatasetWriter::remove_temp_files() {
  for (int b = 0; b < 3; ++b) {
    if (blocks_[b] != nullptr) std::fclose(blocks_[b]);
    blocks_[b] = nullptr;
  }
}

namespace {

// A scratch file for one feature block: made beside the output (same disk, which has room
// for the output anyway) with a unique name, then unlinked at once, so it has no name: two
// imports to one output never share it, and a killed import leaves nothing behind.
Result<std::FILE*> anonymous_scratch_file(const std::string& out, const char* block) {
  std::string name = out + ".tmp-" + std::to_string(::getpid()) + "-" + block + "-XXXXXX";
  const int fd = ::mkstemp(&name[0]);
  if (fd < 0) {
    return Status::error(StatusCode::kIoError, "cannot write '%s': %s", out.c_str(),
                         std::strerror(errno));
  }
  ::unlink(name.c_str());
  std::FILE* file = ::fdopen(fd, "w+b");
  if (file == nullptr) {
    const int err = errno;
    ::close(fd);
    return Status::error(StatusCode::kIoError, "cannot write '%s': %s", out.c_str(),
                         std::strerror(err));
  }
  return file;
}

}  // namespace

Result<std::unique_ptr<PackedDatasetWriter>> PackedDatasetWriter::create(
    const std::string& path, const motion::Skeleton* canonical) {
  if (canonical == nullptr) {
    return Status::error(StatusCode::kInvalidArgument, "PackedDatasetWriter: canonical is null");
  }
  std::unique_ptr<PackedDatasetWriter> w(new PackedDatasetWriter(path, canonical));
  for (int b = 0; b < 3; ++b) {
    // Messages name the output the user gave; the block only as a detail.
    w->block_paths_[b] = path + " (" + kBlockNames[b] + " block)";
    T2MX_ASSIGN_OR_RETURN(w->blocks_[b], anonymous_scratch_file(path, kBlockNames[b]));
  }
  return w;
}

Status PackedDatasetWriter::append_rows(int block, const float* rows, std::uint64_t count) {
  T2MX_RETURN_IF_ERROR(
      write_bytes(blocks_[block], rows, count * kDims[block] * sizeof(float), block_paths_[block]));
  block_rows_[block] += count;
  return Status::success();
}

Status PackedDatasetWriter::add(const MotionSample& sample) {
  if (finished_) {
    return Status::error(StatusCode::kFailedPrecondition, "PackedDatasetWriter: already finished");
  }
  Status valid = validate_sample(sample);
  if (!valid.is_ok()) return valid.with_context("sample '%s'", sample.id.c_str());

  int frames = 0;
  std::vector<float> body;
  std::vector<float> hand;
  std::vector<float> face;
  const ModalitySet& m = sample.modalities;
  if (sample.form == MotionForm::kSmplx) {
    frames = motion::feature_frame_count(static_cast<int>(sample.smplx.frames.size()));
    if (frames < 1) {
      return Status::error(StatusCode::kInvalidArgument, "sample '%s': %zu frames, need >= 2",
                           sample.id.c_str(), sample.smplx.frames.size());
    }
    if (m.body) body.resize(static_cast<size_t>(frames) * motion::kBodyFeatureDim);
    if (m.hand) hand.resize(static_cast<size_t>(frames) * motion::kHandFeatureDim);
    if (m.face) face.resize(static_cast<size_t>(frames) * motion::kFaceFeatureDim);
    Status encoded = motion::encode_features(
        sample.smplx.view(), *canonical_, {}, m.body ? body.data() : nullptr,
        m.hand ? hand.data() : nullptr, m.face ? face.data() : nullptr);
    if (!encoded.is_ok()) return encoded.with_context("sample '%s'", sample.id.c_str());
  } else {
    frames = sample.num_body_frames;
    if (frames < 1) {
      return Status::error(StatusCode::kInvalidArgument, "sample '%s': no body feature frames",
                           sample.id.c_str());
    }
  }
  const std::string& id = sample.id;
  const std::string& source = sample.source;
  std::size_t strings_size = id.size() + source.size() + 2;
  for (const std::string& t : sample.texts) strings_size += t.size() + 1;
  for (const LabelSpan& l : sample.labels) strings_size += l.label.size() + 1;
  if (strings_size > std::numeric_limits<std::uint32_t>::max()) {
    return Status::error(StatusCode::kOutOfRange, "sample '%s': texts too long", id.c_str());
  }

  PackedIndexRecord r{};
  r.body_row = r.hand_row = r.face_row = kNoRows;
  const float* rows[3] = {
      sample.form == MotionForm::kSmplx ? body.data() : sample.body_features.data(), hand.data(),
      face.data()};
  const bool present[3] = {m.body, m.hand, m.face};
  std::uint64_t* row_fields[3] = {&r.body_row, &r.hand_row, &r.face_row};
  for (int b = 0; b < 3; ++b) {
    if (!present[b]) continue;
    *row_fields[b] = block_rows_[b];
    T2MX_RETURN_IF_ERROR(append_rows(b, rows[b], static_cast<std::uint64_t>(frames)));
  }
  r.num_frames = static_cast<std::uint32_t>(frames);
  r.modalities = static_cast<std::uint8_t>((m.body ? kMaskBody : 0) | (m.hand ? kMaskHand : 0) |
                                           (m.face ? kMaskFace : 0));
  r.form = static_cast<std::uint8_t>(sample.form);
  r.quality = static_cast<std::uint8_t>(sample.quality);
  r.split = static_cast<std::uint8_t>(sample.split);
  r.mirrored = sample.mirrored ? 1 : 0;
  r.num_texts = static_cast<std::uint32_t>(sample.texts.size());
  r.strings_offset = strings_.size();
  r.strings_size = static_cast<std::uint32_t>(strings_size);
  r.first_label = static_cast<std::uint32_t>(labels_.size());
  r.num_labels = static_cast<std::uint32_t>(sample.labels.size());
  r.motion_frames = static_cast<std::uint32_t>(
      sample.form == MotionForm::kSmplx ? sample.smplx.frames.size() : frames + 1);
  auto put = [this](const std::string& s) { strings_.append(s.c_str(), s.size() + 1); };
  put(id);
  put(source);
  for (const std::string& t : sample.texts) put(t);
  for (const LabelSpan& l : sample.labels) {
    put(l.label);
    PackedLabelRecord lr{};
    lr.track = static_cast<std::uint8_t>(l.track);
    lr.begin_frame = static_cast<std::uint32_t>(l.begin_frame);
    lr.end_frame = static_cast<std::uint32_t>(l.end_frame);
    lr.intensity = l.intensity;
    labels_.push_back(lr);
  }
  records_.push_back(r);
  // The split groups a motion with its mirror (split.h): ours end in "#mirror"; HumanML3D's own
  // mirrors are named "M<original>".
  if (sample.form == MotionForm::kHumanMl3dBody && sample.mirrored && id.size() > 1 &&
      id[0] == 'M') {
    split_keys_.push_back(source + "/" + id.substr(1));
  } else {
    split_keys_.push_back(source + "/" + id);
  }
  return Status::success();
}

Status PackedDatasetWriter::finish(std::uint64_t seed) {
  if (finished_) {
    return Status::error(StatusCode::kFailedPrecondition, "PackedDatasetWriter: already finished");
  }
  finished_ = true;
  std::vector<Split> given;
  for (const PackedIndexRecord& r : records_) given.push_back(static_cast<Split>(r.split));
  const std::vector<Split> splits = assign_splits(split_keys_, given, seed);
  for (size_t i = 0; i < records_.size(); ++i) {
    records_[i].split = static_cast<std::uint8_t>(splits[i]);
  }
  for (int b = 0; b < 3; ++b) {
    if (std::fflush(blocks_[b]) != 0) {
      return Status::error(StatusCode::kIoError, "%s: flush failed: %s", block_paths_[b].c_str(),
                           std::strerror(errno));
    }
  }

  // Statistics over the train split (all samples when a modality has no train frame).
  std::vector<std::uint8_t> stats;
  std::uint64_t stats_size = packed_stats_size(kDims[0], kDims[1], kDims[2]);
  for (int b = 0; b < 3; ++b) {
    StatsAccumulator train(kDims[b]);
    StatsAccumulator all(kDims[b]);
    if (block_rows_[b] > 0) {
      T2MX_ASSIGN_OR_RETURN(
          platform::MappedFile map,
          platform::MappedFile::map_descriptor(::fileno(blocks_[b]), block_paths_[b].c_str()));
      const float* data = reinterpret_cast<const float*>(map.data());
      for (const PackedIndexRecord& r : records_) {
        const std::uint64_t row = b == 0 ? r.body_row : b == 1 ? r.hand_row : r.face_row;
        if (row == kNoRows) continue;
        const float* rows = data + row * kDims[b];
        all.add(rows, r.num_frames);
        if (r.split == static_cast<std::uint8_t>(Split::kTrain)) train.add(rows, r.num_frames);
      }
    }
    const ModalityStats s = (train.frames() > 0 ? train : all).finish();
    const std::size_t at = stats.size();
    stats.resize(at + sizeof(std::uint64_t) + 2 * kDims[b] * sizeof(float));
    std::memcpy(&stats[at], &s.frames, sizeof(std::uint64_t));
    std::memcpy(&stats[at + 8], s.mean.data(), kDims[b] * sizeof(float));
    std::memcpy(&stats[at + 8 + kDims[b] * sizeof(float)], s.std.data(), kDims[b] * sizeof(float));
  }

  PackedHeader h{};
  std::memcpy(h.magic, kPackedMagic, sizeof(h.magic));
  h.version = kPackedVersion;
  h.header_size = kPackedHeaderSize;
  h.num_samples = records_.size();
  h.num_labels = labels_.size();
  h.body_dim = kDims[0];
  h.hand_dim = kDims[1];
  h.face_dim = kDims[2];
  h.fps = 30;
  h.split_seed = seed;
  h.body_rows = block_rows_[0];
  h.hand_rows = block_rows_[1];
  h.face_rows = block_rows_[2];
  const std::uint64_t sizes[kNumPackedSections] = {records_.size() * sizeof(PackedIndexRecord),
                                                   labels_.size() * sizeof(PackedLabelRecord),
                                                   strings_.size(),
                                                   stats_size,
                                                   block_rows_[0] * kDims[0] * sizeof(float),
                                                   block_rows_[1] * kDims[1] * sizeof(float),
                                                   block_rows_[2] * kDims[2] * sizeof(float)};
  std::uint64_t end = kPackedHeaderSize;
  for (int s = 0; s < kNumPackedSections; ++s) {
    h.sections[s].offset = align_up(end);
    h.sections[s].size = sizes[s];
    end = h.sections[s].offset + sizes[s];
  }
  h.file_size = end;
  h.header_crc32 =
      static_cast<std::uint32_t>(crc32(0L, reinterpret_cast<const Bytef*>(&h),
                                       static_cast<uInt>(offsetof(PackedHeader, header_crc32))));

  // Through platform/atomic_file.h: a per-process temporary beside `path`, renamed on success,
  // so two writers never share a temporary and a failed finish leaves the old file.
  T2MX_ASSIGN_OR_RETURN(platform::AtomicFile out, platform::AtomicFile::create(path_));
  Status status = [&]() -> Status {
    std::uint64_t position = 0;
    T2MX_RETURN_IF_ERROR(out.write(&h, sizeof(h)));
    position = sizeof(h);
    static const char zeros[kPackedAlignment] = {};
    auto pad_to = [&](std::uint64_t target) -> Status {
      T2MX_RETURN_IF_ERROR(out.write(zeros, target - position));
      position = target;
      return Status::success();
    };
    const void* small[4] = {records_.data(), labels_.data(), strings_.data(), stats.data()};
    for (int s = 0; s < 4; ++s) {
      T2MX_RETURN_IF_ERROR(pad_to(h.sections[s].offset));
      if (sizes[s] != 0) T2MX_RETURN_IF_ERROR(out.write(small[s], sizes[s]));
      position += sizes[s];
    }
    std::vector<char> buffer(1 << 20);
    for (int b = 0; b < 3; ++b) {
      T2MX_RETURN_IF_ERROR(pad_to(h.sections[kSectionBody + b].offset));
      std::rewind(blocks_[b]);
      std::uint64_t left = sizes[kSectionBody + b];
      while (left > 0) {
        const std::size_t chunk =
            static_cast<std::size_t>(std::min<std::uint64_t>(left, buffer.size()));
        if (std::fread(buffer.data(), 1, chunk, blocks_[b]) != chunk) {
          return Status::error(StatusCode::kIoError, "%s: read back failed",
                               block_paths_[b].c_str());
        }
        T2MX_RETURN_IF_ERROR(out.write(buffer.data(), chunk));
        left -= chunk;
      }
      position += sizes[kSectionBody + b];
    }
    return out.commit();
  }();
  remove_temp_files();
  return status;
}

}  // namespace t2mx::data
