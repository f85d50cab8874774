// Accuracy against chance (label_accuracy.h).
#include "training/eval/label_accuracy.h"

#include <algorithm>
#include <cassert>

namespace t2mx::eval {

AccuracyReport score_predictions(const std::vector<int>& truth, const std::vector<int>& predicted,
                                 int num_classes) {
  assert(truth.size() == predicted.size());
  AccuracyReport r;
  r.count = static_cast<int>(truth.size());
  r.num_classes = num_classes;
  r.uniform = num_classes > 0 ? 1.0 / num_classes : 0.0;
  if (r.count == 0) return r;
  std::vector<int> frequency(static_cast<std::size_t>(std::max(num_classes, 0)), 0);
  std::vector<int> hits(frequency.size(), 0);
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const bool known = truth[i] >= 0 && truth[i] < num_classes;
    if (truth[i] == predicted[i]) {
      ++r.correct;
      if (known) ++hits[static_cast<std::size_t>(truth[i])];
    }
    if (known) ++frequency[static_cast<std::size_t>(truth[i])];
  }
  int present = 0;
  for (std::size_t c = 0; c < frequency.size(); ++c) {
    if (frequency[c] == 0) continue;
    ++present;
    r.balanced += static_cast<double>(hits[c]) / frequency[c];
  }
  if (present > 0) r.balanced /= present;
  r.accuracy = static_cast<double>(r.correct) / r.count;
  const int most = frequency.empty() ? 0 : *std::max_element(frequency.begin(), frequency.end());
  r.majority = static_cast<double>(most) / r.count;
  return r;
}

}  // namespace t2mx::eval
