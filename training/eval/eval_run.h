// What `t2mx-train eval` does, callable in-process: trains (or loads) the per-part label
// classifier, checks it on the held-out split's real motion, generates a motion for every
// held-out caption with the run's models, and scores each generated part against the caption's
// ground-truth labels. A label span [b, e) of the real motion maps to the generated motion in
// proportion to the lengths ([b, e) * generated frames / real frames): the captions list
// actions in order, so the generated motion should show them in the same order.
#pragma once

#include <cstdint>
#include <string>

#include "runtime/core/result.h"
#include "training/eval/generation_options.h"
#include "training/eval/label_accuracy.h"
#include "training/eval/label_classifier.h"

namespace t2mx::eval {

struct EvalRunOptions {
  std::string run_dir;  // --run
  std::string data;     // --data
  std::string
      classifier;  // --classifier (empty: train one, saved to RUN_DIR/label_classifier.ckpt)
  ClassifierOptions classifier_options;
  GenerationOptions generation;
  int max_captions = 0;  // 0: every held-out caption
  data::Split split = data::Split::kTest;
  int threads = 0;  // LibTorch threads (0: its default)
};

struct PartScores {
  AccuracyReport real;       // classifier on the held-out real motion (its validity check)
  AccuracyReport generated;  // classifier on generated motion vs the captions' labels
};

struct EvalRunReport {
  PartScores parts[kNumEvalParts];
  int captions = 0;
  int generated_frames = 0;
  double seconds = 0.0;
  std::string classifier_path;
};

Result<EvalRunReport> run_evaluation(const EvalRunOptions& options);

std::string report_table(const EvalRunReport& report);
std::string report_json(const EvalRunReport& report);

}  // namespace t2mx::eval
