// SMPL-X sequence: validation and the frame <-> full-pose layout (see smplx_sequence.h).
#include "runtime/motion/smplx_sequence.h"

#include <cmath>

#include "runtime/motion/motion_limits.h"

namespace t2mx::motion {
namespace {

// Returns the index of the first non-finite value, or -1.
int first_non_finite(const float* values, int count) {
  for (int i = 0; i < count; ++i) {
    if (!std::isfinite(values[i])) return i;
  }
  return -1;
}

}  // namespace

SmplxSequenceView SmplxSequence::view() const {
  SmplxSequenceView v;
  v.frames = frames.empty() ? nullptr : frames.data();
  v.num_frames = static_cast<int>(frames.size());
  v.fps = fps;
  v.num_expression = num_expression;
  v.betas = betas.empty() ? nullptr : betas.data();
  v.num_betas = static_cast<int>(betas.size());
  return v;
}

Status validate_sequence(const SmplxSequenceView& s) {
  T2MX_RETURN_IF_ERROR(check_fps(s.fps, "sequence.fps"));
  T2MX_RETURN_IF_ERROR(check_frame_count(s.num_frames, "sequence.num_frames"));
  if (s.num_expression < 0 || s.num_expression > kMaxExpression) {
    return Status::error(StatusCode::kInvalidArgument,
                         "sequence.num_expression must be in [0, %d], got %d", kMaxExpression,
                         s.num_expression);
  }
  if (s.num_betas < 0 || s.num_betas > kMaxBetas) {
    return Status::error(StatusCode::kInvalidArgument,
                         "sequence.num_betas must be in [0, %d], got %d", kMaxBetas, s.num_betas);
  }
  if (s.num_betas > 0 && s.betas == nullptr) {
    return Status::error(StatusCode::kInvalidArgument, "sequence.betas is null with %d betas",
                         s.num_betas);
  }
  if (s.num_frames < 0 || (s.num_frames > 0 && s.frames == nullptr)) {
    return Status::error(StatusCode::kInvalidArgument,
                         "sequence.frames is null or num_frames (%d) is negative", s.num_frames);
  }
  if (s.num_betas > 0) {
    const int bad = first_non_finite(s.betas, s.num_betas);
    if (bad >= 0) {
      return Status::error(StatusCode::kInvalidArgument, "sequence.betas[%d] is not finite", bad);
    }
  }
  // Every float of the frame up to the used expression coefficients.
  constexpr int kPoseFloats = 3 + 3 + kBodyPoseJoints * 3 + 3 + 3 + 3 + 2 * kJointsPerHand * 3;
  static_assert(sizeof(SmplxFrame) == sizeof(float) * (kPoseFloats + kMaxExpression),
                "SmplxFrame must be tightly packed floats");
  for (int t = 0; t < s.num_frames; ++t) {
    const float* values = reinterpret_cast<const float*>(&s.frames[t]);
    const int bad = first_non_finite(values, kPoseFloats + s.num_expression);
    if (bad >= 0) {
      return Status::error(StatusCode::kInvalidArgument,
                           "sequence.frames[%d] has a non-finite value at float %d", t, bad);
    }
  }
  return Status::success();
}

void frame_to_full_pose(const SmplxFrame& f, float pose[kNumJoints][3]) {
  for (int i = 0; i < 3; ++i) {
    pose[0][i] = f.global_orient[i];
    pose[kJawJoint][i] = f.jaw_pose[i];
    pose[kLeftEyeJoint][i] = f.left_eye_pose[i];
    pose[kRightEyeJoint][i] = f.right_eye_pose[i];
    for (int j = 0; j < kBodyPoseJoints; ++j) pose[1 + j][i] = f.body_pose[j][i];
    for (int j = 0; j < kJointsPerHand; ++j) {
      pose[kLeftHandFirstJoint + j][i] = f.left_hand_pose[j][i];
      pose[kRightHandFirstJoint + j][i] = f.right_hand_pose[j][i];
    }
  }
}

void full_pose_to_frame(const float pose[kNumJoints][3], SmplxFrame* f) {
  for (int i = 0; i < 3; ++i) {
    f->global_orient[i] = pose[0][i];
    f->jaw_pose[i] = pose[kJawJoint][i];
    f->left_eye_pose[i] = pose[kLeftEyeJoint][i];
    f->right_eye_pose[i] = pose[kRightEyeJoint][i];
    for (int j = 0; j < kBodyPoseJoints; ++j) f->body_pose[j][i] = pose[1 + j][i];
    for (int j = 0; j < kJointsPerHand; ++j) {
      f->left_hand_pose[j][i] = pose[kLeftHandFirstJoint + j][i];
      f->right_hand_pose[j][i] = pose[kRightHandFirstJoint + j][i];
    }
  }
}

}  // namespace t2mx::motion
