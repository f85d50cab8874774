// AMASS-style SMPL-X `.npz`: `poses` (T, 165) SMPL-X full pose (55 joints, SMPL-X order) or
// (T, 156) SMPL+H (global, 21 body, 15 + 15 hand; no jaw or eyes), or the split keys
// `root_orient` (T,3), `pose_body` (T,63), optional `pose_hand` (T,90), `pose_jaw` (T,3),
// `pose_eye` (T,6); `trans` (T, 3); `betas` (N,) optional; optional `expression` (T, E);
// frame rate in `mocap_framerate` or `mocap_frame_rate` (scalar). AMASS is Z up: the root
// orientation and translation are rotated by -90 degrees about X (Z up -> Y up). Rotating the
// translation alone moves the motion by the constant (W - I) * rest_root, which the features
// discard (they drop the start position and the floor height).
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
// The same for an archive already read (format detection reads it once). `path` names it.
Status read_amass_archive(const exporter::NpzArchive& npz, const std::string& path,
                          const std::string& id, const std::vector<std::string>& texts,
                          const ReaderContext& context, std::vector<MotionSample>* out);

Status read_amass_file(const std::string& path, const std::string& id,
                       const std::vector<std::string>& texts, const ReaderContext& context,
                       std::vector<MotionSample>* out);

}  // namespace t2mx::data
