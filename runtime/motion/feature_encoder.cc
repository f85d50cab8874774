// SMPL-X sequence -> T2M-X features (see feature_encoder.h). Two passes over the sequence: the
// floor, then the features, keeping only two frames of forward kinematics on the stack.
#include "runtime/motion/feature_encoder.h"

#include <cmath>

#include "runtime/motion/body_feature.h"
#include "runtime/motion/forward_kinematics.h"
#include "runtime/motion/rotation.h"

namespace t2mx::motion {
namespace {

// Forward kinematics of one frame, everything the feature needs.
struct PosedFrame {
  float local[kNumJoints][9];
  float world_rotations[kNumJoints][9];
  float positions[kNumJoints][3];
  float heading;
};

void pose_frame(const Skeleton& skeleton, const SmplxFrame& frame, float floor, PosedFrame* out) {
  float full_pose[kNumJoints][3];
  frame_to_full_pose(frame, full_pose);
  pose_to_local_rotations(full_pose, out->local);
  forward_kinematics_first(skeleton, kBodyFeatureJoints, out->local, frame.translation,
                           out->world_rotations, out->positions);
  for (int j = 0; j < kBodyFeatureJoints; ++j) out->positions[j][1] -= floor;
  out->heading = heading_yaw(out->world_rotations[0]);
}

float lowest_body_joint(const Skeleton& skeleton, const SmplxSequenceView& sequence) {
  float lowest = INFINITY;
  PosedFrame posed;
  for (int t = 0; t < sequence.num_frames; ++t) {
    pose_frame(skeleton, sequence.frames[t], 0.0f, &posed);
    for (int j = 0; j < kBodyFeatureJoints; ++j) {
      if (posed.positions[j][1] < lowest) lowest = posed.positions[j][1];
    }
  }
  return lowest;
}

}  // namespace

int feature_frame_count(int num_frames) {
  return num_frames > 1 ? num_frames - 1 : 0;
}

void encode_hand_frame(const float local[kNumJoints][9], float hand[kHandFeatureDim]) {
  for (int k = 0; k < 2 * kJointsPerHand; ++k) {
    matrix_to_rotation_6d(local[kLeftHandFirstJoint + k], hand + 6 * k);
  }
}

void encode_face_frame(const float jaw[9], const float* expression, int num_expression,
                       float face[kFaceFeatureDim]) {
  matrix_to_rotation_6d(jaw, face + kFaceJawSegment.offset);
  float* out = face + kFaceExpressionSegment.offset;
  for (int i = 0; i < kFeatureExpressionCount; ++i) {
    out[i] = (expression != nullptr && i < num_expression) ? expression[i] : 0.0f;
  }
}

Status encode_features(const SmplxSequenceView& sequence, const Skeleton& canonical,
                       const FeatureEncoderOptions& options, float* body, float* hand,
                       float* face) {
  T2MX_RETURN_IF_ERROR(validate_sequence(sequence).with_context("encode_features"));
  if (std::fabs(sequence.fps - kFeatureFps) > 1e-3f) {
    return Status::error(StatusCode::kInvalidArgument,
                         "encode_features: sequence.fps is %g, features are defined at %g fps "
                         "(resample first)",
                         double(sequence.fps), double(kFeatureFps));
  }
  if (sequence.num_frames < 2) {
    return Status::error(StatusCode::kInvalidArgument,
                         "encode_features: sequence.num_frames is %d, at least 2 are needed",
                         sequence.num_frames);
  }
  const float floor =
      options.floor == FloorMode::kLowestBodyJoint ? lowest_body_joint(canonical, sequence) : 0.0f;

  PosedFrame posed[2];
  pose_frame(canonical, sequence.frames[0], floor, &posed[0]);
  const int rows = feature_frame_count(sequence.num_frames);
  for (int t = 0; t < rows; ++t) {
    PosedFrame& now = posed[t % 2];
    PosedFrame& next = posed[(t + 1) % 2];
    pose_frame(canonical, sequence.frames[t + 1], floor, &next);
    if (body != nullptr) {
      BodyFrameJoints a, b;
      a.positions = now.positions;
      a.heading = now.heading;
      a.local_rotations = now.local;
      b.positions = next.positions;
      b.heading = next.heading;
      b.local_rotations = next.local;
      encode_body_frame(a, b, body + static_cast<long>(t) * kBodyFeatureDim);
    }
    if (hand != nullptr)
      encode_hand_frame(now.local, hand + static_cast<long>(t) * kHandFeatureDim);
    if (face != nullptr) {
      encode_face_frame(now.local[kJawJoint], sequence.frames[t].expression,
                        sequence.num_expression, face + static_cast<long>(t) * kFaceFeatureDim);
    }
  }
  return Status::success();
}

}  // namespace t2mx::motion
