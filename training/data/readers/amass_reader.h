// AMASS-style SMPL-X `.npz`: `poses` (T, 165) SMPL-X full pose or (T, 156) SMPL+H, `trans`,
// `betas`, `mocap_frame_rate` or `mocap_framerate`, optional `expression`, read by
// runtime/export's amass_from_npz (smplx_motion_files.h); or, without `poses`, AMASS's split keys
// `root_orient` (T,3), `pose_body` (T,63), optional `pose_hand` (T,90), `pose_jaw` (T,3),
// `pose_eye` (T,6). AMASS is Z up: the sequence is turned to Y up about the canonical skeleton's
// rest pelvis (rotate_sequence_up_axis), so the pelvis lands where the rotated body puts it.
// Samples keep the source frame rate; the import resamples to 30 fps.
#pragma once

#include <string>
#include <vector>

#include "runtime/core/status.h"
#include "runtime/export/npz.h"
#include "training/data/motion_sample.h"
#include "training/data/readers/reader_context.h"

namespace t2mx::data {

// Errors (kInvalidFile) name the file and the key: missing or misshapen arrays, a missing or
// non-positive frame rate, row counts that disagree, fewer than 2 frames, non-finite values.
// context.canonical may be null (then the rotation is about the origin).
// The same for an archive already read (format detection reads it once). `path` names it.
Status read_amass_archive(const exporter::NpzArchive& npz, const std::string& path,
                          const std::string& id, const std::vector<std::string>& texts,
                          const ReaderContext& context, std::vector<MotionSample>* out);

Status read_amass_file(const std::string& path, const std::string& id,
                       const std::vector<std::string>& texts, const ReaderContext& context,
                       std::vector<MotionSample>* out);

}  // namespace t2mx::data
