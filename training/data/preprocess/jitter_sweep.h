// Choosing the smoothing cutoff by measurement (jitter.h): for each candidate cutoff, low-pass
// every noisy motion and record the jitter measure before and after and the mean joint distance
// to the clean motion (when a clean twin is given) before and after. The chosen cutoff is the
// highest candidate that lowers the mean measure by at least `min_reduction` while the distance
// to the clean motion grows by at most `max_distance_growth_m` (the goal: >= 5x and
// <= 5 mm). Without clean twins the distance column is the distance between the filtered and
// the unfiltered input (how far the filter moved the motion), reported but not a limit.
#pragma once

#include <vector>

#include "runtime/core/result.h"
#include "runtime/motion/skeleton.h"
#include "runtime/motion/smplx_sequence.h"

namespace t2mx::data {

struct JitterPair {
  const motion::SmplxSequence* noisy = nullptr;  // borrowed, 30 fps, >= 8 frames
  const motion::SmplxSequence* clean = nullptr;  // borrowed, same frame count; may be null
};

struct JitterSweepRow {
  float cutoff_hz = 0.0f;
  double jitter_before = 0.0;      // mean measure over pairs, unfiltered
  double jitter_after = 0.0;       // mean measure over pairs, filtered
  double distance_before_m = 0.0;  // mean joint distance noisy -> clean (0 without clean)
  double distance_after_m = 0.0;   // filtered -> clean (or filtered -> noisy)
  bool against_clean = false;      // every pair had a clean twin
  double reduction() const { return jitter_after > 0.0 ? jitter_before / jitter_after : 0.0; }
  double distance_growth_m() const { return distance_after_m - distance_before_m; }
};

inline constexpr float kSweepCutoffsHz[] = {2.0f, 3.0f, 4.0f, 5.0f, 6.0f, 7.0f, 8.0f, 9.0f, 10.0f};

// One row per cutoff. Errors: no pairs, a pair that jitter.h's functions refuse.
Result<std::vector<JitterSweepRow>> sweep_jitter(const std::vector<JitterPair>& pairs,
                                                 const std::vector<float>& cutoffs_hz,
                                                 const motion::Skeleton& canonical);

// The chosen cutoff (see above), or 0 when no row meets both limits. Rows without clean twins
// are judged on the reduction alone (moving away from a noisy input is the point).
float choose_cutoff(const std::vector<JitterSweepRow>& rows, double min_reduction = 5.0,
                    double max_distance_growth_m = 0.005);

}  // namespace t2mx::data
