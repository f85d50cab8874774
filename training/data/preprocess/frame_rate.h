// Brings a sample's SMPL-X motion to the features' 30 fps (runtime/motion/resample.h: rotations
// slerped, translation and expression linear) and moves its label spans with it. HumanML3D body
// samples are already at 30 fps (their reader resamples while mapping the 263-dim vectors).
#pragma once

#include "runtime/core/status.h"
#include "training/data/motion_sample.h"

namespace t2mx::data {

// In place. A sample already at 30 fps is left as it is. Errors: resample_sequence's.
Status resample_sample_to_30fps(MotionSample* sample);

}  // namespace t2mx::data
