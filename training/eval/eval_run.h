// What `t2mx-train eval` does, callable in-process: the benchmark of Guo et al. 2022 and T2M-X
// §5 on a packed dataset's held-out split, for one run, as rows of one table.
//
// The scored set is every held-out sample the text-motion extractor can read (whole-body motion
// with a caption; feature_extractor.h), at most max_captions of them. Each row gives one motion
// per scored caption:
//   real       the caption's own motion (so every metric is read on exactly the scored spans);
//   vq         that motion through the run's VQ experts (encode, decode): the ceiling a GPT over
//              these tokens can reach;
//   retrieval  the real motion of the train caption most similar to it (TF-IDF, caption_words.h):
//              the memorisation baseline;
//   generated  the run's GPT and decoders (generate.h), re-sampled in every repetition;
//   runtime    the same run on the device runtime (its int8 .t2mx, runtime_generation.h): the
//              frames an avatar plays, encoded as the data was, re-sampled in every repetition.
// Per row and repetition: R-precision top-1/2/3 in batches of 32 without duplicate captions in a
// batch (metrics.h distinct_caption_order), MM-Dist, FID against the real row's embeddings,
// Diversity (300 pairs), MultiModality (generated rows: mm_generations motions for each of the
// first mm_captions captions, 10 pairs), and per part the label classifier's balanced accuracy
// (label_accuracy.h) with each ground-truth span mapped onto the row's motion in proportion to
// length; seen and unseen captions (a caption is unseen when one of its label combinations,
// label_combinations.h, never occurs in the train split) are scored apart. With pair extractors,
// pair matching (body-hand, body-face, hand-face): R-precision of one part's embedding against
// the other's, MM-Dist, and FID of the two embeddings side by side. A part a run does not make
// (a body-only GPT's hand and face) is reported as "not generated", never as a number; whole-body
// embeddings then see the train mean in its place.
// Every figure is mean +- 1.96 std / sqrt(repeats) over the repetitions.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "runtime/core/result.h"
#include "training/eval/feature_extractor.h"
#include "training/eval/generation_options.h"
#include "training/eval/label_accuracy.h"
#include "training/eval/label_classifier.h"
#include "training/eval/metrics.h"
#include "training/eval/quality_report.h"

namespace t2mx::eval {

struct EvalRunOptions {
  std::string run_dir;  // --run
  std::string data;     // --data
  // --classifier (empty: train one, saved to RUN_DIR/label_classifier.ckpt)
  std::string classifier;
  ClassifierOptions classifier_options;
  // --extractors DIR: text_motion.extractor (and body_hand / body_face / hand_face .extractor
  // with `pairs`); each one missing is trained on the data and saved there. Empty: DATA's folder.
  std::string extractors;
  ExtractorOptions extractor_options;  // kind ignored
  bool pairs = false;
  GenerationOptions generation;
  int max_captions = 0;  // 0: every scored caption
  int repeats = 20;
  int mm_captions = 32;  // 0: no MultiModality
  int mm_generations = 30;
  std::vector<std::string> rows = {"real", "vq", "retrieval", "generated"};
  // --runtime-model: the run converted to a .t2mx (t2mx-convert model), for the "runtime" row
  // (runtime_generation.h); its provenance must name the run's gpt.ckpt.
  std::string runtime_model;
  data::Split split = data::Split::kTest;
  int threads = 0;  // LibTorch threads (0: its default)
  // Called as work advances ("extractor text_motion", "generated", ...); may be empty.
  std::function<void(const std::string& what, int done, int total)> progress;
};

// Whether `name` is a row run_evaluation makes: real, vq, retrieval or generated.
bool is_quality_row(const std::string& name);

Result<EvalRunReport> run_evaluation(const EvalRunOptions& options);

}  // namespace t2mx::eval
