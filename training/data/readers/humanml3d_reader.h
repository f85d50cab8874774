// HumanML3D: a folder with `new_joint_vecs/<name>.npy` ((T, 263) float at 20 fps,
// runtime/motion/humanml3d.h), `texts/<name>.txt` (lines "caption#tagged tokens#start#end") and
// optionally the official `train.txt`, `val.txt`, `test.txt` (one name per line), which set the
// split. Captions whose start/end are 0 describe the whole clip and share one sample; a caption
// with a non-zero start or end cuts the sub-clip [start, end) seconds into a sample of its own
// (id "<name>#<start>-<end>"), as HumanML3D's own loader does.
//
// Which clips are kept follows HumanML3D's and T2M-GPT's dataset loaders by default: a clip
// (the whole file) outside [kHumanMl3dWindowMinFrames, kHumanMl3dWindowEndFrames) frames is left
// out with all its captions; a sub-clip is frames [floor(start * 20), floor(end * 20)) clamped to
// the clip, as a Python slice is, so an end of 0 after a non-zero start is empty, and it too must
// fall in the window. ReaderContext::keep_all_humanml3d_clips keeps everything instead: any clip
// or sub-clip of at least kHumanMl3dMinClipFrames, an end of 0 running to the clip's end, a
// sub-clip reaching past the clip left out. Every clip left out is noted.
//
// Each sample enters as our 260-dim body features at 30 fps (form kHumanMl3dBody, body only).
// HumanML3D ships its own mirrored clips (names starting with 'M'); they are flagged `mirrored`
// and the import does not mirror this source again.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "runtime/core/result.h"
#include "training/data/motion_sample.h"
#include "training/data/readers/reader_context.h"

namespace t2mx::data {

// At 20 fps. HumanML3D's window (its loaders keep lengths in [40, 200)), and the least any clip
// may have when keep_all_humanml3d_clips is set.
inline constexpr int kHumanMl3dWindowMinFrames = 40;
inline constexpr int kHumanMl3dWindowEndFrames = 200;  // exclusive
inline constexpr int kHumanMl3dMinClipFrames = 2;

// True when `folder` has a `new_joint_vecs/` subfolder.
bool is_humanml3d_folder(const std::string& folder);

// The official split of every name listed in root/{train,val,test}.txt (empty when none).
Result<std::map<std::string, Split>> read_humanml3d_splits(const std::string& root);

// Reads root/new_joint_vecs/<name>.npy with root/texts/<name>.txt into one or more samples.
// `splits` from read_humanml3d_splits. Errors (kInvalidFile) name the file: a missing text file,
// shape not (T, 263), fewer than 2 frames, a malformed caption line, non-finite values. Clips
// and sub-clips the rule above leaves out are noted (context.notes) and skipped.
Status read_humanml3d_clip(const std::string& root, const std::string& name,
                           const std::map<std::string, Split>& splits, const ReaderContext& context,
                           std::vector<MotionSample>* out);

}  // namespace t2mx::data
