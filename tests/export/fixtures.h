// Fixture makers shared by the export tests: an SMPL-X-shaped skeleton (55 joints,
// SMPL-X names and parents, random but fixed rest positions), a random but fixed
// animation, and a small skinned mesh (one triangle per bone) with morph targets.
#pragma once

#include "runtime/export/export_inputs.h"

namespace t2mx::exporter::testing {

ExportSkeleton smplx_like_skeleton();
// `frames` frames at 30 fps; frame 1 puts joint 2 in the Z/X/Y gimbal lock (x = 90 deg).
ExportAnimation random_animation(const ExportSkeleton& skeleton, int frames);
// One triangle per bone (parent rest, midpoint, joint rest), weighted to parent and joint;
// `num_targets` morph targets and (num_frames, num_targets) weights.
ExportMesh bone_triangle_mesh(const ExportSkeleton& skeleton, int num_targets, int num_frames);

}  // namespace t2mx::exporter::testing
