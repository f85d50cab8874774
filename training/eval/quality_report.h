// The quality benchmark's figures (eval_run.h makes them): one row per kind of motion scored, as
// a markdown table and as JSON, and that JSON read back (so the reports of several runs, each its
// own `t2mx-train eval --json`, can be merged into one table and one figure: ablation_report.h).
// Torch-free.
#pragma once

#include <string>
#include <vector>

#include "runtime/core/result.h"
#include "training/eval/extractor_kind.h"
#include "training/eval/label_accuracy.h"
#include "training/eval/label_windows.h"
#include "training/eval/metrics.h"

namespace t2mx::eval {

inline constexpr int kSeenUnseen = 2;

struct QualityRow {
  std::string name;
  bool made[kNumEvalParts] = {true, true, true};  // false: the run does not generate the part
  MetricSummary r_precision[3];                   // top-1, top-2, top-3
  MetricSummary mm_dist, fid, diversity, multimodality;  // fid / multimodality: repetitions 0 = n/a
  MetricSummary balanced[kNumEvalParts];
  MetricSummary balanced_by_seen[kSeenUnseen][kNumEvalParts];  // [0] seen, [1] unseen captions
  AccuracyReport accuracy[kNumEvalParts];                      // the last repetition's counts
  bool has_pairs = false;
  MetricSummary pair_r_precision[kNumPairs];  // top-1
  MetricSummary pair_mm_dist[kNumPairs], pair_fid[kNumPairs];
};

struct EvalRunReport {
  std::vector<QualityRow> rows;
  int captions = 0;
  int unseen_captions = 0;
  int repeats = 0;
  int chance_classes[kNumEvalParts] = {0, 0, 0};
  double seconds = 0.0;
  std::string classifier_path;
  std::vector<std::string> extractor_paths;
};

// Whether both parts of pair k (kPairKinds order) are made, given which parts are.
bool pair_made(const bool (&made)[kNumEvalParts], int k);

// A figure as a table cell: "mean ± ci95", "-" without repetitions, "not generated".
std::string summary_cell(const MetricSummary& m, bool made = true);

std::string report_table(const EvalRunReport& report);  // markdown
std::string report_json(const EvalRunReport& report);
// report_json's output read back; `what` names the source in errors (kInvalidFile naming the
// field that is missing or of the wrong type). Of the accuracy counts only `count` is kept.
Result<EvalRunReport> parse_report_json(const std::string& text, const std::string& what);

}  // namespace t2mx::eval
