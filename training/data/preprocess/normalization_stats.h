// Per-modality normalisation statistics (mean and standard deviation of every feature dimension
// over frames), as the VQ experts and the GPT normalise their inputs (T2M-GPT's mean/std).
// The accumulator sums in double around the first row it sees (shifted sums), so large offsets
// such as root height do not cancel precision away.
#pragma once

#include <cstdint>
#include <vector>

namespace t2mx::data {

struct ModalityStats {
  std::uint64_t frames = 0;  // frames measured
  std::vector<float> mean;   // dim values
  std::vector<float> std;    // dim values, population standard deviation (no floor)
};

struct NormalizationStats {
  ModalityStats body;  // 260
  ModalityStats hand;  // 180
  ModalityStats face;  // 56
};

class StatsAccumulator {
 public:
  explicit StatsAccumulator(int dim);
  // Adds `rows` rows of `dim()` floats.
  void add(const float* rows, std::uint64_t count);
  int dim() const { return dim_; }
  std::uint64_t frames() const { return frames_; }
  // Mean and std of everything added (zeros when nothing was added).
  ModalityStats finish() const;

 private:
  int dim_;
  std::uint64_t frames_ = 0;
  std::vector<double> shift_;
  std::vector<double> sum_;
  std::vector<double> sum_squares_;
};

}  // namespace t2mx::data
