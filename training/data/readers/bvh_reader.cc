// Mixamo-style BVH reader (see bvh_reader.h).
#include "training/data/readers/bvh_reader.h"

#include <cmath>
#include <cstring>

#include "runtime/export/smplx_motion_files.h"
#include "runtime/motion/rotation.h"
#include "training/data/readers/mixamo_joint_map.h"
#include "training/data/readers/modality_detection.h"

namespace t2mx::data {
namespace {

using motion::kNumJoints;

void sub3(const float a[3], const float b[3], float out[3]) {
  for (int k = 0; k < 3; ++k) out[k] = a[k] - b[k];
}

bool normalise(float v[3]) {
  const float n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  if (!(n > 1e-8f)) return false;
  for (int k = 0; k < 3; ++k) v[k] /= n;
  return true;
}

}  // namespace

Status bvh_to_smplx(const exporter::BvhMotion& bvh, const motion::Skeleton& canonical,
                    const std::string& what, motion::SmplxSequence* out, bool* has_hands) {
  if (bvh.num_frames < 2) {
    return Status::error(StatusCode::kInvalidArgument, "%s: %d frames, need at least 2",
                         what.c_str(), bvh.num_frames);
  }
  if (!(bvh.frame_time > 0.0) || bvh.frame_time > 1.0) {
    return Status::error(StatusCode::kInvalidArgument, "%s: Frame Time %g is not in (0, 1] s",
                         what.c_str(), bvh.frame_time);
  }
  const int bvh_joints = static_cast<int>(bvh.joints.size());
  // SMPL-X joint -> BVH joint index (-1 unmapped).
  int source[kNumJoints];
  for (int& s : source) s = -1;
  for (int b = 0; b < bvh_joints; ++b) {
    const char* name = strip_joint_namespace(bvh.joints[b].name.c_str());
    for (int i = 0; i < kNumMixamoJoints; ++i) {
      if (std::strcmp(name, kMixamoJoints[i].mixamo_name) == 0) {
        source[kMixamoJoints[i].smplx_joint] = b;
      }
    }
  }
  for (int j = 0; j < 22; ++j) {
    if (source[j] < 0) {
      return Status::error(StatusCode::kInvalidArgument, "%s: no BVH joint for SMPL-X '%s'",
                           what.c_str(), motion::kSmplxJointNames[j]);
    }
  }
  bool hands = true;
  for (int j = motion::kLeftHandFirstJoint; j < kNumJoints; ++j) hands = hands && source[j] >= 0;

  // BVH rest world positions (channels zero: OFFSETs only).
  std::vector<float> rest(static_cast<size_t>(bvh_joints) * 3);
  for (int b = 0; b < bvh_joints; ++b) {
    const int p = bvh.joints[b].parent;
    for (int k = 0; k < 3; ++k)
      rest[3 * b + k] = (p >= 0 ? rest[3 * p + k] : 0.0f) + bvh.joints[b].offset[k];
  }
  // Units: leg length hip -> knee -> ankle in the file's units.
  float leg = 0.0f;
  for (int j : {4, 7}) {
    float bone[3];
    sub3(&rest[3 * source[j]], &rest[3 * source[motion::kSmplxParents[j]]], bone);
    leg += std::sqrt(bone[0] * bone[0] + bone[1] * bone[1] + bone[2] * bone[2]);
  }
  const float metres_per_unit = leg > 3.0f ? 0.01f : 1.0f;

  // Rest-pose corrections C_j (mixamo_joint_map.h).
  float correction[kNumJoints][9];
  for (int j = 0; j < kNumJoints; ++j) motion::set_identity(correction[j]);
  int aim[kNumJoints];
  for (int& a : aim) a = -1;
  for (int i = 0; i < kNumMixamoJoints; ++i)
    aim[kMixamoJoints[i].smplx_joint] = kMixamoJoints[i].aim_child;
  for (int j = 0; j < kNumJoints; ++j) {
    const int parent = motion::kSmplxParents[j];
    const int child = aim[j];
    bool aimed = false;
    if (source[j] >= 0 && child >= 0 && source[child] >= 0) {
      float from[3];
      float to[3];
      sub3(canonical.rest_joints[child], canonical.rest_joints[j], from);
      sub3(&rest[3 * source[child]], &rest[3 * source[j]], to);
      if (normalise(from) && normalise(to)) {
        motion::rotation_between(from, to, correction[j]);
        aimed = true;
      }
    }
    if (!aimed && parent >= 0) std::memcpy(correction[j], correction[parent], sizeof(float) * 9);
  }

  out->fps = static_cast<float>(1.0 / bvh.frame_time);
  out->num_expression = motion::kDefaultExpression;
  out->betas.clear();
  out->frames.assign(bvh.num_frames, motion::SmplxFrame{});
  std::vector<float> world(static_cast<size_t>(bvh_joints) * 9);
  std::vector<float> root_position(3);
  const exporter::BvhChannelLayout channel_layout = exporter::bvh_channel_layout(bvh);
  for (int f = 0; f < bvh.num_frames; ++f) {
    for (int b = 0; b < bvh_joints; ++b) {
      float local[9];
      exporter::bvh_local_rotation(bvh, channel_layout, f, b, local);
      const int p = bvh.joints[b].parent;
      if (p < 0) {
        std::memcpy(&world[9 * b], local, sizeof(local));
      } else {
        motion::multiply(&world[9 * p], local, &world[9 * b]);
      }
    }
    float smplx_world[kNumJoints][9];
    float full_pose[kNumJoints][3] = {};
    for (int j = 0; j < kNumJoints; ++j) {
      const int parent = motion::kSmplxParents[j];
      if (source[j] >= 0) {
        motion::multiply(&world[9 * source[j]], correction[j], smplx_world[j]);
      } else if (parent >= 0) {
        std::memcpy(smplx_world[j], smplx_world[parent], sizeof(smplx_world[j]));
      } else {
        motion::set_identity(smplx_world[j]);
      }
      float local[9];
      if (parent < 0) {
        std::memcpy(local, smplx_world[j], sizeof(local));
      } else {
        motion::multiply_transposed_left(smplx_world[parent], smplx_world[j], local);
      }
      motion::matrix_to_axis_angle(local, full_pose[j]);
    }
    motion::SmplxFrame& frame = out->frames[f];
    motion::full_pose_to_frame(full_pose, &frame);
    float hips[3];
    exporter::bvh_local_translation(bvh, channel_layout, f, source[0], hips);
    // Hips in world units (the BVH root's parent space is the world; a non-root hips joint
    // under an unmapped root would add that root's offset, which Mixamo files do not have).
    for (int k = 0; k < 3; ++k) {
      frame.translation[k] = hips[k] * metres_per_unit - canonical.rest_joints[0][k];
    }
  }
  *has_hands = hands;
  return Status::success();
}

Status read_bvh_file(const std::string& path, const std::string& id,
                     const std::vector<std::string>& texts, const ReaderContext& context,
                     std::vector<MotionSample>* out) {
  if (context.canonical == nullptr) {
    return Status::error(StatusCode::kInvalidArgument, "context.canonical is null");
  }
  T2MX_ASSIGN_OR_RETURN(exporter::BvhMotion bvh, exporter::read_bvh_file(path.c_str()));
  MotionSample sample;
  bool hands = false;
  if (bvh.find_joint(motion::kSmplxJointNames[0]) >= 0) {
    // SMPL-X joint names (t2mx's own BVH export): runtime/export reads those, in metres.
    T2MX_ASSIGN_OR_RETURN(sample.smplx, exporter::smplx_from_bvh(bvh, 1.0f, path.c_str()));
    hands = true;
  } else {
    Status converted = bvh_to_smplx(bvh, *context.canonical, path, &sample.smplx, &hands);
    if (!converted.is_ok()) {
      return Status::error(StatusCode::kInvalidFile, "%s", converted.message());
    }
  }
  sample.id = id;
  sample.source = context.source;
  sample.quality = context.quality;
  sample.texts = texts;
  sample.modalities.body = true;
  sample.modalities.hand = hands && detect_moving_modalities(sample.smplx).hand;
  out->push_back(std::move(sample));
  return Status::success();
}

}  // namespace t2mx::data
