// Scoring class predictions against ground truth for the per-part label classifier: accuracy,
// and the two chance levels it must be read against (always guessing the most frequent true
// class, and guessing uniformly among the part's classes). Torch-free.
#pragma once

#include <vector>

namespace t2mx::eval {

struct AccuracyReport {
  int count = 0;  // predictions scored
  int correct = 0;
  double accuracy = 0.0;  // correct / count (0 when count is 0)
  double majority = 0.0;  // share of the most frequent true class
  double uniform = 0.0;   // 1 / num_classes
  int num_classes = 0;
};

// `truth` and `predicted` have equal sizes; class ids in [0, num_classes).
AccuracyReport score_predictions(const std::vector<int>& truth, const std::vector<int>& predicted,
                                 int num_classes);

}  // namespace t2mx::eval
