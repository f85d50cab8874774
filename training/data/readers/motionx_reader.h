// Motion-X: one `.npy` per sequence, (T, 322) float at 30 fps, SMPL-X parameters per frame in
// the layout of REFERENCE.md (root_orient 0:3, pose_body 3:66, pose_hand 66:156 left then right,
// pose_jaw 156:159, face_expr 159:209, face_shape 209:309 (not used), trans 309:312,
// betas 312:322), with a text file (one description per line; text after '#' is ignored).
// Motion-X's world is taken as Y up, as its released SMPL-X parameters are. The array layout is
// read by runtime/export's motionx_from_npy (smplx_motion_files.h).
#pragma once

#include <string>
#include <vector>

#include "runtime/core/status.h"
#include "runtime/export/npy.h"
#include "training/data/motion_sample.h"
#include "training/data/readers/reader_context.h"

namespace t2mx::data {

inline constexpr int kMotionXDim = 322;
inline constexpr float kMotionXFps = 30.0f;

// Reads `path` into one sample with id `id` and `texts`; modalities by movement
// (modality_detection.h). Errors (kInvalidFile) name the file: motionx_from_npy's (shape,
// dtype, non-finite values) and fewer than 2 frames.
// The same for an array already read. `path` names it.
Status read_motionx_array(const exporter::NpyArray& array, const std::string& path,
                          const std::string& id, const std::vector<std::string>& texts,
                          const ReaderContext& context, std::vector<MotionSample>* out);

Status read_motionx_file(const std::string& path, const std::string& id,
                         const std::vector<std::string>& texts, const ReaderContext& context,
                         std::vector<MotionSample>* out);

}  // namespace t2mx::data
