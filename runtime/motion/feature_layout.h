// The T2M-X whole-body feature layout (paper section 4, ARCHITECTURE.md Conventions): one frame
// at 30 fps is body 260 | hand 180 | face 56. The named segments (offset, length) below are the
// contract between the data pipeline, the VQ experts and the runtime; the model file records
// them and the loader compares them with these constants.
//
// Body (260), all in the heading frame (the root's yaw removed, XZ relative to the root):
//   root        [0, 4)    [0] sine-of-half-angle yaw step (HumanML3D's arcsin of the y of the
//                             per-frame root-rotation quaternion; = -(yaw[t+1] - yaw[t]) / 2,
//                             radians, wrapped); [1], [2] root X, Z displacement to the next
//                             frame (metres per frame, in the NEXT frame's heading frame);
//                             [3] root height above the floor (metres)
//   positions   [4, 67)   joints 1..21: XZ relative to the root, Y = height above the floor (m)
//   velocities  [67, 130) joints 1..21: displacement to the next frame (m per frame at 30 fps)
//   rotations   [130, 256) joints 1..21: parent-relative 6D (first two columns of R)
//   contacts    [256, 260) left ankle (7), left foot (10), right ankle (8), right foot (11):
//                          1 when the joint's squared displacement to the next frame
//                          is < 0.002 m^2 (HumanML3D's threshold, applied at 30 fps), else 0
// Hand (180): left hand joints 25..39 then right hand 40..54, parent-relative 6D.
// Face (56): jaw (joint 22) parent-relative 6D, then 50 SMPL-X expression coefficients.
#pragma once

namespace t2mx::motion {

struct FeatureSegment {
  const char* name;
  int offset;
  int length;
};

inline constexpr float kFeatureFps = 30.0f;

inline constexpr int kBodyFeatureDim = 260;
inline constexpr int kHandFeatureDim = 180;
inline constexpr int kFaceFeatureDim = 56;
inline constexpr int kWholeBodyFeatureDim = kBodyFeatureDim + kHandFeatureDim + kFaceFeatureDim;

inline constexpr FeatureSegment kBodyRootSegment{"body.root", 0, 4};
inline constexpr FeatureSegment kBodyPositionsSegment{"body.positions", 4, 63};
inline constexpr FeatureSegment kBodyVelocitiesSegment{"body.velocities", 67, 63};
inline constexpr FeatureSegment kBodyRotationsSegment{"body.rotations", 130, 126};
inline constexpr FeatureSegment kBodyContactsSegment{"body.contacts", 256, 4};
inline constexpr FeatureSegment kHandLeftSegment{"hand.left", 0, 90};
inline constexpr FeatureSegment kHandRightSegment{"hand.right", 90, 90};
inline constexpr FeatureSegment kFaceJawSegment{"face.jaw", 0, 6};
inline constexpr FeatureSegment kFaceExpressionSegment{"face.expression", 6, 50};

inline constexpr FeatureSegment kBodySegments[] = {kBodyRootSegment, kBodyPositionsSegment,
                                                   kBodyVelocitiesSegment, kBodyRotationsSegment,
                                                   kBodyContactsSegment};
inline constexpr FeatureSegment kHandSegments[] = {kHandLeftSegment, kHandRightSegment};
inline constexpr FeatureSegment kFaceSegments[] = {kFaceJawSegment, kFaceExpressionSegment};

// Channels of the root segment.
inline constexpr int kRootYawStep = 0;  // -(yaw step) / 2, radians
inline constexpr int kRootVelocityX = 1;
inline constexpr int kRootVelocityZ = 2;
inline constexpr int kRootHeight = 3;

inline constexpr int kFeatureExpressionCount = 50;
// Foot contact joints in channel order, and the HumanML3D threshold (squared metres per frame).
inline constexpr int kFootContactJoints[4] = {7, 10, 8, 11};
inline constexpr float kFootContactThreshold = 0.002f;

// The leg joints whose rotations the assembler solves from predicted positions (paper 3.4),
// each with the child whose position aims it. The feet (10, 11) have no child in SMPL-X, so
// their rotations come from the predicted 6D alone.
inline constexpr int kLegJoints[6] = {1, 2, 4, 5, 7, 8};
inline constexpr int kLegChildJoints[6] = {4, 5, 7, 8, 10, 11};

}  // namespace t2mx::motion
