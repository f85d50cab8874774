// Features -> SMPL-X, per frame (see motion_assembler.h for the method).
#include "runtime/motion/motion_assembler.h"

#include <cmath>

#include "runtime/motion/body_feature.h"
#include "runtime/motion/rotation.h"

namespace t2mx::motion {
namespace {

// Index of the leg entry for joint j, or -1.
int leg_index(int joint) {
  for (int i = 0; i < 6; ++i) {
    if (kLegJoints[i] == joint) return i;
  }
  return -1;
}

Status check_finite(const float* values, int count, const char* block) {
  for (int i = 0; i < count; ++i) {
    if (!std::isfinite(values[i])) {
      return Status::error(StatusCode::kInvalidArgument,
                           "assemble_frame: %s feature value %d is not finite", block, i);
    }
  }
  return Status::success();
}

// Orthonormal frame (columns x, y, z) from a primary direction `a` and a secondary `u`:
// x along a, z along a x u, y = z x x. Returns false if a ~ 0 or u is parallel to a.
bool triad(const float a[3], const float u[3], float frame[9]) {
  float x[3] = {a[0], a[1], a[2]};
  const float nx = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
  if (nx < 1e-6f) return false;
  for (float& v : x) v /= nx;
  float z[3] = {x[1] * u[2] - x[2] * u[1], x[2] * u[0] - x[0] * u[2], x[0] * u[1] - x[1] * u[0]};
  const float nz = std::sqrt(z[0] * z[0] + z[1] * z[1] + z[2] * z[2]);
  if (nz < 1e-6f) return false;
  for (float& v : z) v /= nz;
  const float y[3] = {z[1] * x[2] - z[2] * x[1], z[2] * x[0] - z[0] * x[2],
                      z[0] * x[1] - z[1] * x[0]};
  for (int i = 0; i < 3; ++i) {
    frame[3 * i + 0] = x[i];
    frame[3 * i + 1] = y[i];
    frame[3 * i + 2] = z[i];
  }
  return true;
}

void difference(const float a[3], const float b[3], float out[3]) {
  out[0] = a[0] - b[0];
  out[1] = a[1] - b[1];
  out[2] = a[2] - b[2];
}

}  // namespace

MotionAssembler::MotionAssembler(const Skeleton& canonical, const AssemblerOptions& options)
    : skeleton_(canonical), options_(options) {}

void MotionAssembler::reset() {
  root_.reset();
}

Status MotionAssembler::assemble_frame(const float* body, const float* hand, const float* face,
                                       SmplxFrame* out, float (*local_rotations)[9]) {
  if (body == nullptr || out == nullptr) {
    return Status::error(StatusCode::kInvalidArgument, "assemble_frame: body and out must be set");
  }
  T2MX_RETURN_IF_ERROR(check_finite(body, kBodyFeatureDim, "body"));
  if (hand != nullptr) T2MX_RETURN_IF_ERROR(check_finite(hand, kHandFeatureDim, "hand"));
  if (face != nullptr) T2MX_RETURN_IF_ERROR(check_finite(face, kFaceFeatureDim, "face"));
  const float(*rest)[3] = skeleton_.rest_joints;

  // Predicted body joint positions in the heading frame, root at (0, height, 0).
  float predicted[kBodyFeatureJoints][3];
  const float* root = body + kBodyRootSegment.offset;
  predicted[0][0] = 0.0f;
  predicted[0][1] = root[kRootHeight];
  predicted[0][2] = 0.0f;
  for (int j = 1; j < kBodyFeatureJoints; ++j) {
    for (int i = 0; i < 3; ++i) {
      predicted[j][i] = body[kBodyPositionsSegment.offset + 3 * (j - 1) + i];
    }
  }

  float local[kNumJoints][9];
  for (int j = 0; j < kNumJoints; ++j) set_identity(local[j]);
  for (int j = 1; j < kBodyFeatureJoints; ++j) {
    rotation_6d_to_matrix(body + kBodyRotationsSegment.offset + 6 * (j - 1), local[j]);
  }
  if (hand != nullptr) {
    for (int k = 0; k < 2 * kJointsPerHand; ++k) {
      rotation_6d_to_matrix(hand + 6 * k, local[kLeftHandFirstJoint + k]);
    }
  }
  if (face != nullptr) rotation_6d_to_matrix(face + kFaceJawSegment.offset, local[kJawJoint]);

  // Root orientation inside the heading frame from the hips and spine1 around the pelvis.
  float root_in_heading[9];
  {
    float across_rest[3], up_rest[3], across[3], up[3], frame_rest[9], frame[9];
    difference(rest[1], rest[2], across_rest);
    difference(rest[3], rest[0], up_rest);
    difference(predicted[1], predicted[2], across);
    difference(predicted[3], predicted[0], up);
    if (triad(across_rest, up_rest, frame_rest) && triad(across, up, frame)) {
      float frame_rest_t[9];
      transpose(frame_rest, frame_rest_t);
      multiply(frame, frame_rest_t, root_in_heading);
    } else {
      set_identity(root_in_heading);  // degenerate prediction: stand upright
    }
  }

  if (options_.legs_from_positions) {
    // Body forward kinematics in the heading frame, aiming each leg bone at the predicted child.
    float world[kBodyFeatureJoints][9];
    float solved[kBodyFeatureJoints][3];
    for (int i = 0; i < 9; ++i) world[0][i] = root_in_heading[i];
    for (int i = 0; i < 3; ++i) solved[0][i] = predicted[0][i];
    for (int j = 1; j < kBodyFeatureJoints; ++j) {
      const int p = kSmplxParents[j];
      float offset[3], moved[3];
      difference(rest[j], rest[p], offset);
      rotate(world[p], offset, moved);
      for (int i = 0; i < 3; ++i) solved[j][i] = solved[p][i] + moved[i];
      multiply(world[p], local[j], world[j]);
      const int leg = leg_index(j);
      if (leg < 0) continue;
      const int child = kLegChildJoints[leg];
      float bone_rest[3], bone_now[3], bone_target[3];
      difference(rest[child], rest[j], bone_rest);
      rotate(world[j], bone_rest, bone_now);
      difference(predicted[child], solved[j], bone_target);
      if (bone_target[0] * bone_target[0] + bone_target[1] * bone_target[1] +
              bone_target[2] * bone_target[2] <
          1e-12f) {
        continue;  // no direction to aim at: keep the predicted rotation
      }
      float swing[9], aimed[9];
      rotation_between(bone_now, bone_target, swing);
      multiply(swing, world[j], aimed);
      for (int i = 0; i < 9; ++i) world[j][i] = aimed[i];
      multiply_transposed_left(world[p], world[j], local[j]);
    }
  }

  // Global orientation = heading * root-in-heading; translation from the integrated root.
  const float heading = root_.heading();
  float heading_matrix[9];
  yaw_to_matrix(heading, heading_matrix);
  multiply(heading_matrix, root_in_heading, local[0]);

  for (int j = 0; j < kNumJoints; ++j) {
    float* aa = nullptr;
    if (j == 0) {
      aa = out->global_orient;
    } else if (j <= kNumBodyJoints) {
      aa = out->body_pose[j - 1];
    } else if (j == kJawJoint) {
      aa = out->jaw_pose;
    } else if (j == kLeftEyeJoint) {
      aa = out->left_eye_pose;
    } else if (j == kRightEyeJoint) {
      aa = out->right_eye_pose;
    } else if (j < kRightHandFirstJoint) {
      aa = out->left_hand_pose[j - kLeftHandFirstJoint];
    } else {
      aa = out->right_hand_pose[j - kRightHandFirstJoint];
    }
    matrix_to_axis_angle(local[j], aa);
  }
  out->translation[0] = root_.x() - rest[0][0];
  out->translation[1] = root[kRootHeight] - rest[0][1];
  out->translation[2] = root_.z() - rest[0][2];
  for (int i = 0; i < kMaxExpression; ++i) {
    out->expression[i] = (face != nullptr && i < kFeatureExpressionCount)
                             ? face[kFaceExpressionSegment.offset + i]
                             : 0.0f;
  }
  if (local_rotations != nullptr) {
    for (int j = 0; j < kNumJoints; ++j) {
      for (int i = 0; i < 9; ++i) local_rotations[j][i] = local[j][i];
    }
  }

  root_.advance(root);
  return Status::success();
}

Status assemble_sequence(const Skeleton& canonical, const AssemblerOptions& options,
                         const float* body, const float* hand, const float* face, int num_frames,
                         SmplxFrame* out) {
  if (num_frames < 0 || (num_frames > 0 && (body == nullptr || out == nullptr))) {
    return Status::error(StatusCode::kInvalidArgument,
                         "assemble_sequence: body/out null or num_frames (%d) negative",
                         num_frames);
  }
  MotionAssembler assembler(canonical, options);
  for (int t = 0; t < num_frames; ++t) {
    const long row = t;
    T2MX_RETURN_IF_ERROR(
        assembler
            .assemble_frame(body + row * kBodyFeatureDim,
                            hand != nullptr ? hand + row * kHandFeatureDim : nullptr,
                            face != nullptr ? face + row * kFaceFeatureDim : nullptr, &out[t])
            .with_context("frame %d", t));
  }
  return Status::success();
}

}  // namespace t2mx::motion
