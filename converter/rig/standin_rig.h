// The license-free stand-in rig: SMPL-X's 55-joint tree with human proportions (1.75 m, feet on
// the floor, T-pose facing +Z, left = +X), a mesh of rounded capsules, one per bone (fingers,
// jaw and eyes included), skinned with smooth weights that blend half-and-half at every joint,
// three shape blend shapes (height, girth, shoulder_width) and five expression blend shapes
// (smile, frown, jaw_open, brows_up, eyes_closed). Made entirely by this code, so the demo shows a
// face and hands with no licensed asset; assets/standin.t2mxrig is its output
// (`t2mx-convert standin-rig -o assets/standin.t2mxrig`). It has no pose correctives.
#pragma once

#include "runtime/rig/rig_builder.h"

namespace t2mx::converter {

// Builds the stand-in rig. Deterministic: the same code gives the same rig.
rig::RigSource make_standin_rig();

}  // namespace t2mx::converter
