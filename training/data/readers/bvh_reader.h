// BVH (Mixamo-style exports) -> SMPL-X parameters on the canonical skeleton. Joints are matched
// by name through kMixamoJoints (a "mixamorig:" style prefix is ignored); each BVH rotation is
// re-expressed against the canonical rest pose with the per-joint rest-pose correction of
// mixamo_joint_map.h. Units: a file whose leg (hip to foot, summed OFFSETs) is longer than 3
// units is taken as centimetres (Mixamo's), else metres. The root translation puts the pelvis
// where the BVH's hips are; the BVH is taken as Y up. Modalities: the body (the
// mapped body joints must all exist), hands when all 30 finger joints exist and move.
// Samples keep the file's frame rate (1 / Frame Time); the import resamples to 30 fps.
// A BVH that names the SMPL-X joints themselves (t2mx's own export; "pelvis" present) is read
// by runtime/export's smplx_from_bvh instead (metres, no correction needed).
#pragma once

#include <string>
#include <vector>

#include "runtime/core/status.h"
#include "runtime/export/bvh.h"
#include "training/data/motion_sample.h"
#include "training/data/readers/reader_context.h"

namespace t2mx::data {

// Converts a parsed BVH. Errors (kInvalidArgument naming the joint): a body joint missing
// from the file, fewer than 2 frames, a bad frame time.
Status bvh_to_smplx(const exporter::BvhMotion& bvh, const motion::Skeleton& canonical,
                    const std::string& what, motion::SmplxSequence* out, bool* has_hands);

// Reads `path` (context.canonical must be set). Errors name the file.
Status read_bvh_file(const std::string& path, const std::string& id,
                     const std::vector<std::string>& texts, const ReaderContext& context,
                     std::vector<MotionSample>* out);

}  // namespace t2mx::data
