// Left/right mirroring (see mirror.h).
#include "runtime/motion/mirror.h"

namespace t2mx::motion {

int mirror_joint(int joint) {
  if (joint >= kLeftHandFirstJoint && joint < kRightHandFirstJoint) return joint + kJointsPerHand;
  if (joint >= kRightHandFirstJoint && joint < kNumJoints) return joint - kJointsPerHand;
  switch (joint) {
    case 1:
      return 2;
    case 2:
      return 1;
    case 4:
      return 5;
    case 5:
      return 4;
    case 7:
      return 8;
    case 8:
      return 7;
    case 10:
      return 11;
    case 11:
      return 10;
    case 13:
      return 14;
    case 14:
      return 13;
    case 16:
      return 17;
    case 17:
      return 16;
    case 18:
      return 19;
    case 19:
      return 18;
    case 20:
      return 21;
    case 21:
      return 20;
    case kLeftEyeJoint:
      return kRightEyeJoint;
    case kRightEyeJoint:
      return kLeftEyeJoint;
    default:
      return joint;
  }
}

void mirror_frame(const SmplxFrame& in, SmplxFrame* out) {
  float pose[kNumJoints][3], mirrored[kNumJoints][3];
  frame_to_full_pose(in, pose);
  for (int j = 0; j < kNumJoints; ++j) {
    const float* aa = pose[mirror_joint(j)];
    mirrored[j][0] = aa[0];
    mirrored[j][1] = -aa[1];
    mirrored[j][2] = -aa[2];
  }
  const float tx = -in.translation[0], ty = in.translation[1], tz = in.translation[2];
  if (out != &in) *out = in;  // expression and anything not mirrored
  full_pose_to_frame(mirrored, out);
  out->translation[0] = tx;
  out->translation[1] = ty;
  out->translation[2] = tz;
}

Status mirror_sequence(const SmplxSequenceView& in, SmplxSequence* out) {
  T2MX_RETURN_IF_ERROR(validate_sequence(in).with_context("mirror_sequence"));
  if (out == nullptr) {
    return Status::error(StatusCode::kInvalidArgument, "mirror_sequence: out is null");
  }
  out->fps = in.fps;
  out->num_expression = in.num_expression;
  out->betas.assign(in.betas, in.betas + in.num_betas);
  out->frames.resize(static_cast<size_t>(in.num_frames));
  for (int t = 0; t < in.num_frames; ++t) mirror_frame(in.frames[t], &out->frames[t]);
  return Status::success();
}

}  // namespace t2mx::motion
