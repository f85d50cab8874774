// The skeleton the synthetic benchmark poses by default: the rest joints the stand-in rig is
// designed around (converter/rig/standin_rig.cc: 1.75 m, T-pose facing +Z, left = +X, feet on
// the floor, symmetric about x = 0), copied here so the generator needs no rig file. The rig's
// own rest_skeleton() (joints regressed from its mesh) is close to but not bit-equal with these
// design values; `t2mx-train data synth --rig assets/standin.t2mxrig` poses on the file's
// skeleton instead.
#pragma once

#include "runtime/motion/skeleton.h"

namespace t2mx::synth {

motion::Skeleton standin_design_skeleton();

}  // namespace t2mx::synth
