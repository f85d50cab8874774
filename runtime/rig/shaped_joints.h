// The rest joints of one body shape: J_shaped = J_template + J_shapedirs * betas, the one
// place the rig driver (set_shape) and the exporters (skeleton, pelvis) compute them.
#pragma once

#include <cstdint>

#include "runtime/rig/rig.h"

namespace t2mx::rig {

// Writes the 55 x 3 shaped rest joint positions (metres, Y up) of `rig` for `betas` into
// `out_joints` (55 * 3 floats, caller-owned). Uses the first min(num_betas,
// rig.shape().num_components) betas; `betas` may be null when num_betas is 0. No heap.
void shaped_rest_joints(const Rig& rig, const float* betas, std::uint32_t num_betas,
                        float* out_joints);

}  // namespace t2mx::rig
