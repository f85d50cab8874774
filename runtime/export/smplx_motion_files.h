// SMPL-X motion files: reading and writing motion::SmplxSequence in the three layouts
// t2mx meets.
//
// 1. AMASS (.npz, SMPL-X "N" releases): poses (F, 165) = global 3 | body 63 | jaw 3 |
//    left eye 3 | right eye 3 | left hand 45 | right hand 45 (axis-angle, full pose order),
//    trans (F, 3), betas (B,), mocap_frame_rate (older files: mocap_framerate), gender
//    (string), surface_model_type 'smplx'; we also write the split keys AMASS has
//    (root_orient, pose_body, pose_hand, pose_jaw, pose_eye) and, beyond AMASS, expression
//    (F, E) so a face survives the trip. AMASS is Z up: the writer turns our Y-up sequence
//    into Z up and the reader turns it back (a rotation of -90 degrees about X takes Z up to
//    Y up: (x, y, z) -> (x, z, -y)). Reading also accepts SMPL+H poses (F, 156: no jaw or
//    eyes).
// 2. Motion-X (.npy): (F, 322) float32 at 30 fps: root_orient [0:3], pose_body [3:66],
//    pose_hand [66:156] (left 45 then right 45), pose_jaw [156:159], face_expr [159:209],
//    face_shape [209:309], trans [309:312], betas [312:322]. Eyes are not stored (read as
//    zero). We write face_shape as zeros (SmplxSequence has no FLAME face shape) and the first
//    10 betas on every frame. Motion-X is taken to be Y up (no rotation).
// 3. t2mx's own (.npz), Y up, named as the smplx Python package's forward() arguments so
//    the arrays feed it directly: format 't2mx-smplx-motion-1', fps, betas (B,),
//    global_orient, transl, jaw_pose, leye_pose, reye_pose (F, 3), body_pose (F, 63),
//    left_hand_pose, right_hand_pose (F, 45), expression (F, E). float32.
//
// 4. BVH (.bvh) that names all 55 SMPL-X joints (as t2mx's own BVH export does): local
//    rotations become axis-angle, the root's translation is its position channels minus its
//    OFFSET (our writer puts the rest pelvis there), fps = 1 / Frame Time, zero shape and
//    expression. Distances are divided by `units_per_metre` (1: the file is in metres).
//
// Rotating a sequence between Z up and Y up moves the body about the origin, and SMPL-X
// rotates it about the rest pelvis, so the translation needs the rest pelvis position of
// the sequence's shape (`pelvis_rest`, from the rig: J_template[0] + J_shape_dirs * betas).
// Pass {0, 0, 0} when unknown; then the root position is off by (R - I) * pelvis_rest.
//
// Host-side (allocates). Errors name the file, key and the shape expected.
#pragma once

#include <string>
#include <vector>

#include "runtime/core/result.h"
#include "runtime/export/npz.h"
#include "runtime/motion/smplx_sequence.h"

namespace t2mx::exporter {

constexpr const char* kT2mxMotionFormat = "t2mx-smplx-motion-1";
constexpr int kAmassPoseDims = 165;
constexpr int kAmassSmplhPoseDims = 156;
constexpr int kMotionXDims = 322;
constexpr float kMotionXFps = 30.0f;

// Which layout a file is in.
enum class SmplxFileLayout {
  kT2mx,
  kAmass,
  kMotionX,
  kBvh,
};

// Rotates a whole Y-up sequence to Z up (`to_z_up`) or back, about the origin (see above).
void rotate_sequence_up_axis(motion::SmplxSequence* sequence, const float pelvis_rest[3],
                             bool to_z_up);

// Moves the pivot of a Z-up -> Y-up turn already applied to `sequence` (e.g. by reading an
// AMASS file with pelvis_rest = `applied_pivot`) to `pivot`: only the translations change
// (t += (q - I) (pivot - applied_pivot)), so an archive read once with a zero pivot can take
// the rest pelvis of the betas it carried.
void move_z_up_to_y_up_pivot(motion::SmplxSequence* sequence, const float applied_pivot[3],
                             const float pivot[3]);

// --- AMASS ---
Result<NpzArchive> make_amass_npz(const motion::SmplxSequence& sequence, const std::string& gender,
                                  const float pelvis_rest[3]);
// `what` names the source in messages.
Result<motion::SmplxSequence> amass_from_npz(const NpzArchive& archive, const float pelvis_rest[3],
                                             const char* what);

// --- Motion-X ---
Result<NpyArray> make_motionx_npy(const motion::SmplxSequence& sequence);
Result<motion::SmplxSequence> motionx_from_npy(const NpyArray& array, const char* what);

// --- t2mx ---
Result<NpzArchive> make_t2mx_motion_npz(const motion::SmplxSequence& sequence);
Result<motion::SmplxSequence> t2mx_motion_from_npz(const NpzArchive& archive, const char* what);

// --- BVH with SMPL-X joint names ---
struct BvhMotion;
Result<motion::SmplxSequence> smplx_from_bvh(const BvhMotion& bvh, float units_per_metre,
                                             const char* what);

// The npz keys the t2mx and AMASS layouts use: reading an npz inflates only these members.
std::vector<std::string> smplx_motion_keys();

// Reads any of them: .bvh is a SMPL-X-named BVH in metres; .npy is Motion-X; an .npz with key
// 'format' is ours, one with 'poses' is AMASS; anything else is kInvalidFile listing the keys
// found. `layout` (optional) says which it was. Frame rates outside [1, 1000] fps and more than
// motion::kMaxFrames frames are refused (runtime/motion/motion_limits.h).
Result<motion::SmplxSequence> read_smplx_motion_file(const char* path, const float pelvis_rest[3],
                                                     SmplxFileLayout* layout = nullptr);

// Writes `sequence` in `layout` (AMASS: deflated npz, with `gender`; Motion-X: npy;
// t2mx: deflated npz).
Status write_smplx_motion_file(const char* path, const motion::SmplxSequence& sequence,
                               SmplxFileLayout layout, const float pelvis_rest[3],
                               const std::string& gender = "neutral");

}  // namespace t2mx::exporter
