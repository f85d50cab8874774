// The examples the per-part label classifier learns from and is scored on: every ground-truth
// LabelSpan of a packed dataset (the synthetic benchmark's labels) becomes one window of one
// part's feature rows with a class id in that part's label set.
//
// Classes per part (eval parts, not the packed tracks one to one):
//   body  the action name with its side ("wave:left", "wave:right", "walk"), so a wave with the
//         wrong arm is wrong; over the 260 body dims;
//   hand  the gesture name ("fist:left_hand" -> "fist"), over the 90 dims of the hand it names
//         (left: [0, 90), right: [90, 180) of the hand rows), so both hands share one classifier;
//   face  the expression name, over the 56 face dims.
// Windows are `window` feature frames; a span shorter than that is padded by repeating its edge
// frames, so timing inside a long span is sampled by the crop start the caller picks.
//
// Torch-free; views borrow the PackedDataset, which must outlive them.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "training/data/packed/packed_dataset.h"

namespace t2mx::eval {

enum class EvalPart { kBody = 0, kHand = 1, kFace = 2 };
inline constexpr int kNumEvalParts = 3;
const char* eval_part_name(EvalPart part);  // "body_action", "hand_gesture", "face_expression"

// A packed label as a classifier class: its part, class name and feature columns.
struct PartLabel {
  EvalPart part = EvalPart::kBody;
  std::string name;
  int column_offset = 0;  // first feature column within the part's modality rows
  int column_count = 0;   // the classifier's input width for the part
};
PartLabel part_label(data::LabelTrack track, std::string_view label);
// Input width of a part's classifier: 260, 90, 56.
int part_input_dim(EvalPart part);

// One labelled span of one sample.
struct LabelWindow {
  std::size_t sample = 0;
  EvalPart part = EvalPart::kBody;
  int label = 0;  // index into the part's LabelVocabulary
  int column_offset = 0;
  int begin_frame = 0;  // feature frames, [begin, end), clipped to the sample's frames
  int end_frame = 0;
};

// The sorted class names of one part.
struct LabelVocabulary {
  std::vector<std::string> names;
  int index_of(std::string_view name) const;  // -1 when absent
};

// The class names of each part found in `dataset` (all splits, so train and test agree).
std::vector<LabelVocabulary> collect_vocabularies(const data::PackedDataset& dataset);

// Every label span of `split` whose part's modality the sample has and whose clipped span has at
// least `min_frames` frames, in sample then label order.
std::vector<LabelWindow> collect_windows(const data::PackedDataset& dataset, data::Split split,
                                         const std::vector<LabelVocabulary>& vocabularies,
                                         int min_frames);

// Copies `window` frames starting at `start` (frames outside [0, num_frames) repeat the edge)
// of columns [column_offset, column_offset + column_count) out of `rows` (num_frames x row_dim)
// into `out` (window x column_count, row-major), normalised as (x - mean) / std with the
// column's mean and std (each row_dim values; std floored at `min_std`).
void copy_window(const float* rows, int num_frames, int row_dim, int column_offset,
                 int column_count, int start, int window, const std::vector<float>& mean,
                 const std::vector<float>& std, float min_std, float* out);

}  // namespace t2mx::eval
