// Cutoff sweep for the jitter filter (see jitter_sweep.h).
#include "training/data/preprocess/jitter_sweep.h"

#include "training/data/preprocess/jitter.h"

namespace t2mx::data {

Result<std::vector<JitterSweepRow>> sweep_jitter(const std::vector<JitterPair>& pairs,
                                                 const std::vector<float>& cutoffs_hz,
                                                 const motion::Skeleton& canonical) {
  if (pairs.empty()) return Status::error(StatusCode::kInvalidArgument, "sweep_jitter: no pairs");
  std::vector<double> before(pairs.size());
  std::vector<double> distance_before(pairs.size(), 0.0);
  for (size_t i = 0; i < pairs.size(); ++i) {
    T2MX_ASSIGN_OR_RETURN(before[i], measure_jitter(*pairs[i].noisy, canonical));
    if (pairs[i].clean != nullptr) {
      T2MX_ASSIGN_OR_RETURN(distance_before[i],
                            mean_joint_distance(*pairs[i].noisy, *pairs[i].clean, canonical));
    }
  }
  bool all_clean = true;
  for (const JitterPair& p : pairs) all_clean = all_clean && p.clean != nullptr;
  std::vector<JitterSweepRow> rows;
  for (float cutoff : cutoffs_hz) {
    JitterSweepRow row;
    row.cutoff_hz = cutoff;
    row.against_clean = all_clean;
    for (size_t i = 0; i < pairs.size(); ++i) {
      motion::SmplxSequence filtered;
      T2MX_RETURN_IF_ERROR(lowpass_sequence(*pairs[i].noisy, cutoff, &filtered));
      T2MX_ASSIGN_OR_RETURN(double after, measure_jitter(filtered, canonical));
      const motion::SmplxSequence& reference =
          pairs[i].clean != nullptr ? *pairs[i].clean : *pairs[i].noisy;
      T2MX_ASSIGN_OR_RETURN(double distance, mean_joint_distance(filtered, reference, canonical));
      row.jitter_before += before[i];
      row.jitter_after += after;
      row.distance_before_m += distance_before[i];
      row.distance_after_m += distance;
    }
    const double n = static_cast<double>(pairs.size());
    row.jitter_before /= n;
    row.jitter_after /= n;
    row.distance_before_m /= n;
    row.distance_after_m /= n;
    rows.push_back(row);
  }
  return rows;
}

float choose_cutoff(const std::vector<JitterSweepRow>& rows, double min_reduction,
                    double max_distance_growth_m) {
  float best = 0.0f;
  for (const JitterSweepRow& row : rows) {
    const bool close = !row.against_clean || row.distance_growth_m() <= max_distance_growth_m;
    if (row.reduction() >= min_reduction && close && row.cutoff_hz > best) {
      best = row.cutoff_hz;
    }
  }
  return best;
}

}  // namespace t2mx::data
