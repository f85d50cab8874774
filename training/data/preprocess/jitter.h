// Jitter in motion data (paper §3: IDEA400's video-derived motion "exhibits jitters"): a measure
// and a zero-phase low-pass filter.
//
// Measure: the share of joint-position energy above a cutoff frequency. Joint positions of all
// 55 joints come from forward kinematics on the canonical skeleton; each coordinate's series is
// detrended (least-squares line, so walking's steady drift is not counted), Hann-windowed,
// zero-padded to a power of two >= 2T and transformed; the share is the power above the cutoff
// over the power above DC, summed over every coordinate. Clean human motion keeps almost all of
// its energy below a few Hz; per-frame noise spreads evenly up to the Nyquist frequency (15 Hz).
//
// Filter: a 2nd-order Butterworth low-pass run forwards then backwards (zero phase, 4th-order
// magnitude, -6 dB at the cutoff), on every joint rotation as a quaternion (signs made
// continuous first, renormalised after), on the translation and on the expression coefficients.
// Edges are padded by odd reflection and the filter state starts at steady state, so a still
// motion stays exactly still.
//
// Host-side: allocates working memory.
#pragma once

#include "runtime/core/result.h"
#include "runtime/motion/skeleton.h"
#include "runtime/motion/smplx_sequence.h"

namespace t2mx::data {

// The frequency above which energy counts as jitter. Walking's step rate is ~2 Hz and its
// harmonics that matter stay below ~5 Hz.
inline constexpr float kJitterMeasureCutoffHz = 6.0f;
// The filter's default cutoff, chosen by measurement (jitter_sweep.h; training/data/README.md
// has the table): the highest swept cutoff (2..10 Hz in 1 Hz steps) that lowered the measure
// >= 5x while moving joints <= 5 mm further from the clean motion. On the synthetic benchmark's
// noisy subset (`t2mx-train data jitter --synth 20 --sweep`) 8 Hz gave 7.3x (9 Hz only 4.4x) and
// brought the joints closer to clean (14.2 -> 9.6 mm); the data tests' own noisy motions agree.
inline constexpr float kDefaultSmoothingCutoffHz = 8.0f;

// Share in [0, 1] of joint-position energy above `cutoff_hz`. Errors: fewer than 8 frames,
// a cutoff outside (0, fps / 2), an invalid sequence.
Result<double> measure_jitter(const motion::SmplxSequence& sequence,
                              const motion::Skeleton& canonical,
                              float cutoff_hz = kJitterMeasureCutoffHz);

// `out` = `in` low-passed at `cutoff_hz` (see above); `out` may be `&in`. Errors: cutoff outside
// (0, fps / 2), fewer than 2 frames.
Status lowpass_sequence(const motion::SmplxSequence& in, float cutoff_hz,
                        motion::SmplxSequence* out);

// Mean distance (metres) between the corresponding joints (all 55) of two equally long
// sequences, positions by forward kinematics on `canonical`.
Result<double> mean_joint_distance(const motion::SmplxSequence& a, const motion::SmplxSequence& b,
                                   const motion::Skeleton& canonical);

// Zero-phase 2nd-order Butterworth low-pass of one series (`count` values with `stride` floats
// between them), in place; exposed for tests. Leaves the values as they are unless
// 0 < `cutoff_hz` < `fps` / 2 (any positive cutoff, however small, is safe).
void lowpass_series(float* values, int count, int stride, float cutoff_hz, float fps);

}  // namespace t2mx::data
