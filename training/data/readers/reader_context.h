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
};

}  // namespace t2mx::data
