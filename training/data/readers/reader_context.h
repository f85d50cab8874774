// What every dataset reader needs besides the file: the canonical skeleton (BVH retargeting
// aims bones against it), the source name and quality tag to stamp on the samples, and where to
// put notes about parts of a file it had to leave out.
#pragma once

#include <string>
#include <vector>

#include "runtime/motion/skeleton.h"
#include "training/data/motion_sample.h"

namespace t2mx::data {

struct ReaderContext {
  const motion::Skeleton* canonical = nullptr;  // borrowed; must outlive the read
  std::string source;                           // MotionSample::source of every sample
  Quality quality = Quality::kHigh;
  // Readers append "<file>: <what was left out and why>" for parts they skip while the rest of
  // the file is read (e.g. one HumanML3D caption whose sub-clip is too short). May be null.
  std::vector<std::string>* notes = nullptr;
  // HumanML3D only (humanml3d_reader.h). false (the default) keeps what HumanML3D's and
  // T2M-GPT's loaders keep: clips and sub-clips of [40, 200) frames at 20 fps, a caption's end of
  // 0 after a non-zero start giving an empty (left out) sub-clip. true keeps every clip and
  // sub-clip of at least 2 frames and runs such a caption to the clip's end.
  bool keep_all_humanml3d_clips = false;
};

}  // namespace t2mx::data
