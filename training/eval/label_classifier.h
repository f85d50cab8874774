// The per-part label classifier that scores motions (the issue's "small classifier trained on
// the benchmark's ground-truth labels"): for each part (body action, hand gesture, face
// expression; label_windows.h) a small 1-D convolutional network over a window of that part's
// normalised feature rows (conv k5 -> conv k5 stride 2 -> conv k3, ReLU, mean and max pooling
// over time, linear -> softmax over the part's classes). It is trained on the train split's
// LabelSpans and must itself be accurate on the test split's real motion before its verdict on
// generated motion means anything (evaluate()).
//
// A span longer than the window is classified by averaging the softmax of windows every
// window/2 frames across it; training draws one random window inside a random span.
//
// Checkpoint (training/train/checkpoint.h, stage "label_classifier"): modules
// "classifier_<part>" (weights plus buffers "mean" and "stddev": the dataset's train statistics
// of the part's modality), notes "window", "channels", "class_naming" (2: body classes keep
// their side), "parts" and "labels_<part>" (class names,
// one a line).
//
// Ownership: LabelClassifier owns its networks (LibTorch is kept out of this header); it is
// movable, not copyable. Datasets passed in are borrowed for the call only.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "runtime/core/result.h"
#include "training/data/packed/packed_dataset.h"
#include "training/eval/label_accuracy.h"
#include "training/eval/label_windows.h"

namespace t2mx::eval {

struct ClassifierOptions {
  int window = 32;      // feature frames per window (about 1 s at 30 fps)
  int channels = 64;    // width of every convolution
  int steps = 800;      // optimizer steps per part
  int batch_size = 64;  // windows per step
  float learning_rate = 2e-3f;
  std::uint64_t seed = 1;
  int min_frames = 8;  // spans shorter than this are skipped
};

class LabelClassifier {
 public:
  // Trains one network per part that has train-split labels. Errors: kInvalidArgument when no
  // part has any train label (naming the dataset's sample count), kInternal for a LibTorch error.
  static Result<LabelClassifier> train(const data::PackedDataset& dataset,
                                       const ClassifierOptions& options);
  // Errors: checkpoint.h's, kInvalidFile naming a missing or malformed note.
  static Result<LabelClassifier> load(const std::string& path);
  Status save(const std::string& path) const;

  LabelClassifier(LabelClassifier&&) noexcept;
  LabelClassifier& operator=(LabelClassifier&&) noexcept;
  ~LabelClassifier();

  bool has_part(EvalPart part) const;
  // The part's classes (empty when !has_part).
  const LabelVocabulary& vocabulary(EvalPart part) const;
  int window() const;

  // Class of frames [begin, end) of `rows` (num_frames x row_dim, de-normalised features of the
  // part's modality), columns from `column_offset` (PartLabel). Requires has_part(part).
  int predict(EvalPart part, const float* rows, int num_frames, int row_dim, int column_offset,
              int begin, int end) const;

  // The classifier's own validity check: accuracy on every labelled span of `split`.
  AccuracyReport evaluate(const data::PackedDataset& dataset, data::Split split,
                          EvalPart part) const;

 private:
  struct State;
  explicit LabelClassifier(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace t2mx::eval
