// Adapters from t2mx's own types to the exporters' plain inputs (export_inputs.h): an
// SMPL-X sequence (runtime/motion) becomes an ExportAnimation, a rig (runtime/rig) an
// ExportSkeleton with the sequence's shape and an ExportMesh with the expression basis as
// morph targets. Then `export_motion` writes any of the formats by the file name.
//
// What the mesh carries and what it leaves out: the rest mesh is the template plus the shape
// blend shapes for the sequence's betas, and the joints are the same shaped rest joints
// (J_template + J_shape_dirs * betas); skin weights are each vertex's 4 largest, renormalised;
// morph targets are the first num_expression expression components, weighted per frame by the
// sequence's expression. Pose correctives (SMPL-X posedirs) and the small joint shift that
// expression causes have no place in glTF skinning and are not exported.
//
// Host-side (target t2mx_export_rig); allocates.
#pragma once

#include <string>
#include <vector>

#include "runtime/core/result.h"
#include "runtime/export/export_inputs.h"
#include "runtime/motion/smplx_sequence.h"
#include "runtime/rig/rig.h"

namespace t2mx::exporter {

// The SMPL-X 55-joint skeleton (names, parents) with `rig`'s rest joints for `betas`
// (missing betas are zero, extra ones beyond the rig's basis are ignored).
ExportSkeleton skeleton_from_rig(const rig::Rig& rig, const std::vector<float>& betas);
// The same from a bare rest pose (no rig).
ExportSkeleton skeleton_from_rest(const motion::Skeleton& skeleton);

// Local rotations (Rodrigues of each joint's axis-angle) and translations of every frame.
// Errors: motion::validate_sequence's, or an empty sequence.
Result<ExportAnimation> animation_from_sequence(const motion::SmplxSequence& sequence);

// The rig's shaped mesh, skin and expression morph targets, with per-frame weights from
// `sequence`. Errors: kInvalidFile when the rig has no faces (nothing to draw).
Result<ExportMesh> mesh_from_rig(const rig::Rig& rig, const motion::SmplxSequence& sequence);

// Rest position of the pelvis for `betas` (what smplx_motion_files.h calls pelvis_rest).
void pelvis_rest_from_rig(const rig::Rig& rig, const std::vector<float>& betas, float pelvis[3]);

enum class ExportFormat {
  kGlb,     // .glb
  kBvh,     // .bvh
  kAmass,   // .npz in the AMASS layout
  kT2mx,    // .npz in t2mx's own layout
  kMotionX  // .npy
};

// .glb -> kGlb, .bvh -> kBvh, .npz -> kAmass, .npy -> kMotionX. Errors: kInvalidArgument
// naming the path for any other extension.
Result<ExportFormat> export_format_for_path(const std::string& path);

struct MotionExportOptions {
  std::string gender = "neutral";  // AMASS 'gender'
  float bvh_units_per_metre = 1.0f;
};

// Writes `sequence` on `rig` to `path` in `format`. The rig is optional for the npz/npy
// formats (null: the pelvis rest position is taken as the origin), required for BVH and glb.
Status export_motion(const motion::SmplxSequence& sequence, const rig::Rig* rig,
                     ExportFormat format, const std::string& path,
                     const MotionExportOptions& options = {});

}  // namespace t2mx::exporter
