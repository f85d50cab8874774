// The Mixamo -> SMPL-X joint table (see mixamo_joint_map.h).
#include "training/data/readers/mixamo_joint_map.h"

#include <cstring>

namespace t2mx::data {

// {Mixamo name, SMPL-X joint, SMPL-X joint that aims the bone}; comments give SMPL-X names.
const MixamoJoint kMixamoJoints[] = {
    {"Hips", 0, 3},                // pelvis -> spine1
    {"LeftUpLeg", 1, 4},           // left_hip -> left_knee
    {"LeftLeg", 4, 7},             // left_knee -> left_ankle
    {"LeftFoot", 7, 10},           // left_ankle -> left_foot
    {"LeftToeBase", 10, -1},       // left_foot (leaf)
    {"RightUpLeg", 2, 5},          // right_hip -> right_knee
    {"RightLeg", 5, 8},            // right_knee -> right_ankle
    {"RightFoot", 8, 11},          // right_ankle -> right_foot
    {"RightToeBase", 11, -1},      // right_foot (leaf)
    {"Spine", 3, 6},               // spine1 -> spine2
    {"Spine1", 6, 9},              // spine2 -> spine3
    {"Spine2", 9, 12},             // spine3 -> neck
    {"Neck", 12, 15},              // neck -> head
    {"Head", 15, -1},              // head (leaf)
    {"LeftShoulder", 13, 16},      // left_collar -> left_shoulder
    {"LeftArm", 16, 18},           // left_shoulder -> left_elbow
    {"LeftForeArm", 18, 20},       // left_elbow -> left_wrist
    {"LeftHand", 20, 28},          // left_wrist -> left_middle1
    {"LeftHandIndex1", 25, 26},    // left_index1 -> left_index2
    {"LeftHandIndex2", 26, 27},    // left_index2 -> left_index3
    {"LeftHandIndex3", 27, -1},    // left_index3 (leaf)
    {"LeftHandMiddle1", 28, 29},   // left_middle1 -> left_middle2
    {"LeftHandMiddle2", 29, 30},   // left_middle2 -> left_middle3
    {"LeftHandMiddle3", 30, -1},   // left_middle3 (leaf)
    {"LeftHandPinky1", 31, 32},    // left_pinky1 -> left_pinky2
    {"LeftHandPinky2", 32, 33},    // left_pinky2 -> left_pinky3
    {"LeftHandPinky3", 33, -1},    // left_pinky3 (leaf)
    {"LeftHandRing1", 34, 35},     // left_ring1 -> left_ring2
    {"LeftHandRing2", 35, 36},     // left_ring2 -> left_ring3
    {"LeftHandRing3", 36, -1},     // left_ring3 (leaf)
    {"LeftHandThumb1", 37, 38},    // left_thumb1 -> left_thumb2
    {"LeftHandThumb2", 38, 39},    // left_thumb2 -> left_thumb3
    {"LeftHandThumb3", 39, -1},    // left_thumb3 (leaf)
    {"RightShoulder", 14, 17},     // right_collar -> right_shoulder
    {"RightArm", 17, 19},          // right_shoulder -> right_elbow
    {"RightForeArm", 19, 21},      // right_elbow -> right_wrist
    {"RightHand", 21, 43},         // right_wrist -> right_middle1
    {"RightHandIndex1", 40, 41},   // right_index1 -> right_index2
    {"RightHandIndex2", 41, 42},   // right_index2 -> right_index3
    {"RightHandIndex3", 42, -1},   // right_index3 (leaf)
    {"RightHandMiddle1", 43, 44},  // right_middle1 -> right_middle2
    {"RightHandMiddle2", 44, 45},  // right_middle2 -> right_middle3
    {"RightHandMiddle3", 45, -1},  // right_middle3 (leaf)
    {"RightHandPinky1", 46, 47},   // right_pinky1 -> right_pinky2
    {"RightHandPinky2", 47, 48},   // right_pinky2 -> right_pinky3
    {"RightHandPinky3", 48, -1},   // right_pinky3 (leaf)
    {"RightHandRing1", 49, 50},    // right_ring1 -> right_ring2
    {"RightHandRing2", 50, 51},    // right_ring2 -> right_ring3
    {"RightHandRing3", 51, -1},    // right_ring3 (leaf)
    {"RightHandThumb1", 52, 53},   // right_thumb1 -> right_thumb2
    {"RightHandThumb2", 53, 54},   // right_thumb2 -> right_thumb3
    {"RightHandThumb3", 54, -1},   // right_thumb3 (leaf)
};
const int kNumMixamoJoints = static_cast<int>(sizeof(kMixamoJoints) / sizeof(kMixamoJoints[0]));

const char* strip_joint_namespace(const char* name) {
  const char* colon = std::strrchr(name, ':');
  return colon == nullptr ? name : colon + 1;
}

}  // namespace t2mx::data
