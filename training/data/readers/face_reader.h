// Face-only sequences (BAUM-derived data). t2mx's own simple format, one `.npz` per sequence:
//   jaw_pose    (T, 3)  float, axis-angle of SMPL-X joint 22 (jaw), radians, parent-relative
//   expression  (T, E)  float, SMPL-X expression coefficients, 1 <= E <= 100 (50 typical)
//   fps         ()      float, frames per second (> 0)
//   label       ()      string, optional: the expression's name, e.g. "happiness"
// plus an optional `<stem>.txt` beside it (one description per line). The label becomes a
// kFaceExpression LabelSpan over the whole sequence, and the text when there is no .txt.
// The body rests in the zero pose at the origin; only the face modality is marked present.
// (With Python: np.savez(path, jaw_pose=j, expression=e, fps=np.float32(25), label='smile').)
#pragma once

#include <string>
#include <vector>

#include "runtime/core/status.h"
#include "runtime/export/npz.h"
#include "training/data/motion_sample.h"
#include "training/data/readers/reader_context.h"

namespace t2mx::data {

// Errors (kInvalidFile) name the file and key: missing jaw_pose / expression / fps, shapes,
// row counts that disagree, fps <= 0, fewer than 2 frames, non-finite values, a non-string label.
// The same for an archive already read. `path` names it.
Status read_face_archive(const exporter::NpzArchive& npz, const std::string& path,
                         const std::string& id, const std::vector<std::string>& texts,
                         const ReaderContext& context, std::vector<MotionSample>* out);

// True when the archive looks like this format: `jaw_pose` and `expression` and no body pose
// (`poses` / `pose_body`).
bool is_face_archive(const exporter::NpzArchive& npz);

Status read_face_file(const std::string& path, const std::string& id,
                      const std::vector<std::string>& texts, const ReaderContext& context,
                      std::vector<MotionSample>* out);

}  // namespace t2mx::data
