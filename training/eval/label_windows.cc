// Ground-truth label spans as classifier windows (label_windows.h).
#include "training/eval/label_windows.h"

#include <algorithm>
#include <set>

#include "runtime/motion/feature_layout.h"

namespace t2mx::eval {

const char* eval_part_name(EvalPart part) {
  switch (part) {
    case EvalPart::kBody:
      return "body_action";
    case EvalPart::kHand:
      return "hand_gesture";
    case EvalPart::kFace:
      return "face_expression";
  }
  return "unknown";
}

int part_input_dim(EvalPart part) {
  switch (part) {
    case EvalPart::kBody:
      return motion::kBodyFeatureDim;
    case EvalPart::kHand:
      return motion::kHandLeftSegment.length;
    case EvalPart::kFace:
      return motion::kFaceFeatureDim;
  }
  return 0;
}

PartLabel part_label(data::LabelTrack track, std::string_view label) {
  PartLabel out;
  const std::size_t colon = label.find(':');
  const std::string_view base = label.substr(0, colon);
  const std::string_view qualifier =
      colon == std::string_view::npos ? std::string_view() : label.substr(colon + 1);
  out.name = std::string(base);
  switch (track) {
    case data::LabelTrack::kBodyAction:
      out.part = EvalPart::kBody;
      out.name = std::string(label);  // the side is part of the class: left/right is scored
      break;
    case data::LabelTrack::kHandGesture:
      out.part = EvalPart::kHand;
      out.column_offset = qualifier == "right_hand" ? motion::kHandRightSegment.offset
                                                    : motion::kHandLeftSegment.offset;
      break;
    case data::LabelTrack::kFaceExpression:
      out.part = EvalPart::kFace;
      out.name = std::string(label);
      break;
  }
  out.column_count = part_input_dim(out.part);
  return out;
}

int LabelVocabulary::index_of(std::string_view name) const {
  const auto it = std::lower_bound(names.begin(), names.end(), name);
  if (it == names.end() || *it != name) return -1;
  return static_cast<int>(it - names.begin());
}

namespace {

bool sample_has_part(const data::PackedSampleView& s, EvalPart part) {
  switch (part) {
    case EvalPart::kBody:
      return s.body != nullptr;
    case EvalPart::kHand:
      return s.hand != nullptr;
    case EvalPart::kFace:
      return s.face != nullptr;
  }
  return false;
}

}  // namespace

std::vector<LabelVocabulary> collect_vocabularies(const data::PackedDataset& dataset) {
  std::set<std::string> names[kNumEvalParts];
  for (std::size_t i = 0; i < dataset.num_samples(); ++i) {
    for (const data::PackedLabelView& l : dataset.sample(i).labels) {
      const PartLabel p = part_label(l.track, l.label);
      names[static_cast<int>(p.part)].insert(p.name);
    }
  }
  std::vector<LabelVocabulary> out(kNumEvalParts);
  for (int p = 0; p < kNumEvalParts; ++p) out[p].names.assign(names[p].begin(), names[p].end());
  return out;
}

std::vector<LabelWindow> collect_windows(const data::PackedDataset& dataset, data::Split split,
                                         const std::vector<LabelVocabulary>& vocabularies,
                                         int min_frames) {
  std::vector<LabelWindow> out;
  for (std::size_t i = 0; i < dataset.num_samples(); ++i) {
    const data::PackedSampleView s = dataset.sample(i);
    if (s.split != split) continue;
    for (const data::PackedLabelView& l : s.labels) {
      const PartLabel p = part_label(l.track, l.label);
      if (!sample_has_part(s, p.part)) continue;
      LabelWindow w;
      w.sample = i;
      w.part = p.part;
      w.label = vocabularies[static_cast<int>(p.part)].index_of(p.name);
      w.column_offset = p.column_offset;
      w.begin_frame = std::clamp(l.begin_frame, 0, s.num_frames);
      w.end_frame = std::clamp(l.end_frame, 0, s.num_frames);
      if (w.label < 0 || w.end_frame - w.begin_frame < min_frames) continue;
      out.push_back(w);
    }
  }
  return out;
}

void copy_window(const float* rows, int num_frames, int row_dim, int column_offset,
                 int column_count, int start, int window, const std::vector<float>& mean,
                 const std::vector<float>& std, float min_std, float* out) {
  for (int t = 0; t < window; ++t) {
    const int frame = std::clamp(start + t, 0, num_frames - 1);
    const float* row = rows + static_cast<std::size_t>(frame) * row_dim + column_offset;
    for (int c = 0; c < column_count; ++c) {
      const int column = column_offset + c;
      const float scale = std::max(std[column], min_std);
      out[t * column_count + c] = (row[c] - mean[column]) / scale;
    }
  }
}

}  // namespace t2mx::eval
