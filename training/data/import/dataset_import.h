// The import pipeline behind `t2mx-train data import`: scan a source, read every file with its
// reader (a file that fails is named with its reason and skipped; the rest go on), bring each
// sample to 30 fps, measure its jitter and low-pass it when asked, add its mirror, and write the
// packed dataset (which assigns the seeded split and the normalisation statistics).
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "runtime/core/status.h"
#include "runtime/motion/skeleton.h"
#include "training/data/import/source_format.h"
#include "training/data/motion_sample.h"
#include "training/data/preprocess/jitter.h"

namespace t2mx::data {

enum class SmoothingMode {
  kAuto,  // low-pass lower-quality sources (the paper smooths IDEA400), not high-quality ones
  kOn,
  kOff,
};

struct ImportOptions {
  SourceFormat format = SourceFormat::kAuto;
  std::string source;              // MotionSample::source; empty: the scanned folder's name
  std::optional<Quality> quality;  // default: lower for Motion-X, high otherwise
  // Add a mirrored copy of every SMPL-X sample with a body or hands (paper Table 2: mirroring
  // for body and hand motion; face-only samples are not mirrored).
  bool mirror = true;
  SmoothingMode smoothing = SmoothingMode::kAuto;
  float smoothing_cutoff_hz = kDefaultSmoothingCutoffHz;
  // HumanML3D: keep every clip, not only HumanML3D's [40, 200)-frame window
  // (ReaderContext::keep_all_humanml3d_clips).
  bool keep_all_humanml3d_clips = false;
  std::uint64_t seed = 1;                       // the split's seed
  const motion::Skeleton* canonical = nullptr;  // borrowed, required
};

struct ImportReport {
  std::size_t files_total = 0;
  std::size_t files_read = 0;
  std::vector<std::string> skipped;  // "<file>: <reason>", one per skipped file
  std::vector<std::string> notes;    // parts of files left out (reader notes)
  std::size_t samples_written = 0;   // mirrors included
  std::size_t mirrors_written = 0;
  // Jitter (jitter.h measure) of the SMPL-X samples that had enough frames, mean over samples,
  // before and after smoothing (equal when nothing was smoothed).
  std::size_t jitter_measured = 0;
  std::size_t smoothed = 0;
  double mean_jitter_before = 0.0;
  double mean_jitter_after = 0.0;
};

// Called after each file with (files done, files total).
using ImportProgress = std::function<void(std::size_t, std::size_t)>;

// Prepares one sample read by a reader, in place: resample to 30 fps, measure jitter (added to
// `report`), smooth when `smooth`. Errors name the sample.
Status prepare_sample(MotionSample* sample, const motion::Skeleton& canonical, bool smooth,
                      float cutoff_hz, ImportReport* report);

// Runs the whole import of `src` into the packed file `out`. Returns an error only when
// nothing could be written (bad options, unreadable source, no sample imported, output not
// writable, an output that is the input or one of its files); skipped files are listed in
// `report`. The output is replaced atomically (PackedDatasetWriter).
Status import_dataset(const std::string& src, const std::string& out, const ImportOptions& options,
                      ImportReport* report, const ImportProgress& progress = {});

}  // namespace t2mx::data
