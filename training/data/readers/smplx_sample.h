// Turning a whole-body SMPL-X sequence read from a file into a MotionSample: the one place the
// AMASS, Motion-X and t2mx-npz readers share, so they agree on the frame minimum, the stamped
// fields and the modality rule.
#pragma once

#include <string>
#include <vector>

#include "runtime/core/status.h"
#include "runtime/motion/smplx_sequence.h"
#include "training/data/motion_sample.h"
#include "training/data/readers/reader_context.h"

namespace t2mx::data {

// Appends one sample with `id`, `texts`, `context`'s source and quality and `sequence` (moved
// in) to `out`. Modalities are by movement (modality_detection.h), with the body always present
// (these sources always capture it). Fails (kInvalidFile, naming `path`) when the sequence has
// fewer than 2 frames; `out` is then unchanged.
Status append_smplx_sample(motion::SmplxSequence sequence, const std::string& path,
                           const std::string& id, const std::vector<std::string>& texts,
                           const ReaderContext& context, std::vector<MotionSample>* out);

}  // namespace t2mx::data
