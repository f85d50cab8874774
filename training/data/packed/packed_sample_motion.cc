// A packed sample back to SMPL-X and JSON (see packed_sample_motion.h).
#include "training/data/packed/packed_sample_motion.h"

#include <cctype>
#include <cstdio>
#include <vector>

#include "runtime/motion/feature_encoder.h"
#include "runtime/motion/feature_layout.h"
#include "runtime/motion/motion_assembler.h"

namespace t2mx::data {
namespace {

std::string lower(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// The body features of the canonical skeleton standing still in its rest pose (for face-only
// samples, which have no body of their own).
Result<std::vector<float>> rest_body_features(const motion::Skeleton& canonical) {
  motion::SmplxSequence rest;
  rest.frames.resize(2);
  std::vector<float> body(motion::kBodyFeatureDim);
  motion::FeatureEncoderOptions options;
  options.floor = motion::FloorMode::kLowestBodyJoint;
  T2MX_RETURN_IF_ERROR(
      motion::encode_features(rest.view(), canonical, options, body.data(), nullptr, nullptr));
  return body;
}

}  // namespace

std::string json_string(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char escaped[8];
      std::snprintf(escaped, sizeof(escaped), "\\u%04x", c);
      out += escaped;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

Result<std::size_t> find_sample_by_text(const PackedDataset& dataset, const std::string& text) {
  const std::string wanted = lower(text);
  for (std::size_t i = 0; i < dataset.num_samples(); ++i) {
    for (std::string_view t : dataset.sample(i).texts) {
      if (lower(t).find(wanted) != std::string::npos) return i;
    }
  }
  return Status::error(StatusCode::kNotFound, "no text of the %zu samples contains '%s'",
                       dataset.num_samples(), text.c_str());
}

Result<motion::SmplxSequence> sample_motion(const PackedDataset& dataset, std::size_t index,
                                            const motion::Skeleton& canonical) {
  if (index >= dataset.num_samples()) {
    return Status::error(StatusCode::kOutOfRange, "sample index %zu: the dataset has %zu samples",
                         index, dataset.num_samples());
  }
  const PackedSampleView sample = dataset.sample(index);
  const int frames = sample.num_frames;
  if (frames <= 0) {
    return Status::error(StatusCode::kInvalidArgument, "sample %zu ('%.*s') has no feature frame",
                         index, static_cast<int>(sample.id.size()), sample.id.data());
  }
  std::vector<float> body;
  const float* body_rows = sample.body;
  if (body_rows == nullptr) {
    T2MX_ASSIGN_OR_RETURN(const std::vector<float> rest, rest_body_features(canonical));
    body.reserve(static_cast<std::size_t>(frames) * rest.size());
    for (int f = 0; f < frames; ++f) body.insert(body.end(), rest.begin(), rest.end());
    body_rows = body.data();
  }
  motion::SmplxSequence sequence;
  sequence.fps = motion::kFeatureFps;
  sequence.frames.resize(static_cast<std::size_t>(frames));
  const Status assembled =
      motion::assemble_sequence(canonical, motion::AssemblerOptions{}, body_rows, sample.hand,
                                sample.face, frames, sequence.frames.data());
  if (!assembled.is_ok()) {
    return assembled.with_context("sample %zu ('%.*s')", index, static_cast<int>(sample.id.size()),
                                  sample.id.data());
  }
  return sequence;
}

std::string sample_json(const PackedDataset& dataset, std::size_t index) {
  const PackedSampleView s = dataset.sample(index);
  const auto str = [](std::string_view v) { return json_string(std::string(v)); };
  std::string out = "{\"index\": " + std::to_string(index) + ", \"id\": " + str(s.id) +
                    ", \"source\": " + str(s.source) + ", \"split\": " + str(split_name(s.split)) +
                    ", \"quality\": " + str(quality_name(s.quality)) +
                    ", \"form\": " + str(motion_form_name(s.form)) +
                    ", \"mirrored\": " + (s.mirrored ? "true" : "false") + ", \"modalities\": [";
  bool first = true;
  for (const auto& [present, name] : {std::pair<bool, const char*>{s.modalities.body, "body"},
                                      {s.modalities.hand, "hand"},
                                      {s.modalities.face, "face"}}) {
    if (!present) continue;
    out += std::string(first ? "" : ", ") + "\"" + name + "\"";
    first = false;
  }
  char fps[32];
  std::snprintf(fps, sizeof(fps), "%g", static_cast<double>(motion::kFeatureFps));
  out += "], \"feature_frames\": " + std::to_string(s.num_frames) + ", \"fps\": " + fps +
         ", \"texts\": [";
  for (std::size_t i = 0; i < s.texts.size(); ++i) out += (i ? ", " : "") + str(s.texts[i]);
  out += "], \"labels\": [";
  for (std::size_t i = 0; i < s.labels.size(); ++i) {
    const PackedLabelView& l = s.labels[i];
    char numbers[192];
    std::snprintf(numbers, sizeof(numbers),
                  ", \"begin_frame\": %d, \"end_frame\": %d, \"begin_seconds\": %.3f, "
                  "\"end_seconds\": %.3f, \"intensity\": %.4f}",
                  l.begin_frame, l.end_frame, l.begin_frame / motion::kFeatureFps,
                  l.end_frame / motion::kFeatureFps, static_cast<double>(l.intensity));
    out += std::string(i ? ", " : "") + "{\"track\": " + str(label_track_name(l.track)) +
           ", \"label\": " + str(l.label) + numbers;
  }
  return out + "]}";
}

}  // namespace t2mx::data
