// The evaluator's feature extractors (Guo et al. 2022, REFERENCE.md "Evaluation protocol"; the
// paper's §5 and Table 5): two towers trained contrastively on the train split so that a matching
// pair lands close in a shared embedding space, which is what R-precision, MM-Dist, FID,
// Diversity and MultiModality are measured in (metrics.h).
//
// Kinds (one checkpoint each):
//   text_motion  captions (word embeddings learned on the train split's captions, BiGRU; not the
//                generator's CLIP encoder, so the evaluator shares nothing with the model it
//                judges) vs whole-body motion (body + hand + face);
//   body_hand, body_face, hand_face
//                one part's motion vs another's, for pair matching (does the generated hand go
//                with the generated body?).
// A motion tower: the parts' feature rows normalised by the dataset's statistics (each std
// floored at a tenth of its part's mean std, so near-constant columns do not magnify decoder
// error) -> conv k4 s2 -> LeakyReLU -> conv k4 s2 -> LeakyReLU (x4 downsampling, Guo's
// movement encoder) -> BiGRU over the valid steps -> linear -> unit length. Trained on the
// train-split samples that have every part the kind needs, with a symmetric InfoNCE loss
// (temperature 0.1); pairs whose captions are equal are not counted as negatives of each other.
// Embeddings have unit length, so distances lie in [0, 2].
//
// A motion given to embed_motions may lack a part the kind needs (a body-only model): that part's
// rows are then the train mean (zero after normalisation), an avatar holding its average pose.
//
// Checkpoint (training/train/checkpoint.h, stage "extractor_<kind>"): modules "tower_a",
// "tower_b", "stats" (buffers mean_<part>, std_<part>); notes "kind", "width", "dims" and, for
// text_motion, "words" (the vocabulary, one word a line).
//
// Ownership: FeatureExtractor owns its networks (LibTorch stays out of this header); movable.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "runtime/core/result.h"
#include "training/data/packed/packed_dataset.h"
#include "training/eval/extractor_kind.h"
#include "training/eval/metrics.h"

namespace t2mx::eval {

// One motion as the extractors read it: de-normalised feature rows of each part (num_frames x
// the dataset's dim), null where the motion has no such part. Borrowed.
struct MotionRows {
  int num_frames = 0;
  const float* rows[3] = {nullptr, nullptr, nullptr};  // body, hand, face
};
MotionRows motion_rows(const data::PackedSampleView& sample);

struct ExtractorOptions {
  ExtractorKind kind = ExtractorKind::kTextMotion;
  int width = 128;      // conv channels, GRU hidden size per direction, embedding size
  int steps = 1500;     // optimizer steps
  int batch_size = 64;  // pairs per step
  float learning_rate = 1e-3f;
  int max_frames = 320;  // longer motions are cropped at random (training only)
  std::uint64_t seed = 1;
  std::function<void(int step, int steps, float loss)> progress;  // may be empty
};

class FeatureExtractor {
 public:
  // Errors: kInvalidArgument when fewer than batch_size train samples have the kind's parts
  // (naming how many do), kInternal for a LibTorch error.
  static Result<FeatureExtractor> train(const data::PackedDataset& dataset,
                                        const ExtractorOptions& options);
  // Errors: checkpoint.h's, kInvalidFile naming a missing or malformed note.
  static Result<FeatureExtractor> load(const std::string& path);
  Status save(const std::string& path) const;

  FeatureExtractor(FeatureExtractor&&) noexcept;
  FeatureExtractor& operator=(FeatureExtractor&&) noexcept;
  ~FeatureExtractor();

  ExtractorKind kind() const;
  // Tower a: captions (text_motion) or the first part's motion; tower b: the (other) motion.
  EmbeddingMatrix embed_texts(const std::vector<std::string>& captions) const;  // text_motion
  EmbeddingMatrix embed_motions(const std::vector<MotionRows>& motions, bool tower_b) const;
  // Samples the extractor can learn from / score: `split`, every part the kind needs, >= 4
  // frames, and a caption for text_motion. Indices into `dataset`.
  std::vector<std::size_t> usable_samples(const data::PackedDataset& dataset,
                                          data::Split split) const;

 private:
  struct State;
  explicit FeatureExtractor(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace t2mx::eval
