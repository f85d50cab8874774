// Scoring class predictions against ground truth for the per-part label classifier: accuracy,
// balanced accuracy (mean per-class recall, so a frequent class cannot carry the score), and the
// chance levels they must be read against (always guessing the most frequent true class; guessing
// uniformly among the part's classes, which is also the balanced accuracy of any constant
// guess). Torch-free.
#pragma once

#include <vector>

namespace t2mx::eval {

struct AccuracyReport {
  int count = 0;  // predictions scored
  int correct = 0;
  double accuracy = 0.0;  // correct / count (0 when count is 0)
  double majority = 0.0;  // share of the most frequent true class
  double uniform = 0.0;   // 1 / num_classes
  // Mean over the classes that occur in `truth` of (correct predictions of the class / its
  // occurrences); 0 when count is 0.
  double balanced = 0.0;
  int num_classes = 0;
};

// `truth` and `predicted` have equal sizes; class ids in [0, num_classes).
AccuracyReport score_predictions(const std::vector<int>& truth, const std::vector<int>& predicted,
                                 int num_classes);

}  // namespace t2mx::eval
