// The Mixamo -> SMPL-X joint table used by the BVH reader, with the bone that aims each joint.
//
// Rest-pose / offset correction (the paper fixes Mixamo's hand offsets by hand, §3): a BVH
// rotation is relative to ITS rest pose (all channels zero), whose bones point along its OFFSETs;
// an SMPL-X rotation is relative to the canonical rest pose. The two rest poses are both T-poses
// but their bones do not point the same way, worst in the hands (Mixamo's fingers are spread and
// its thumbs splay forward). For each SMPL-X joint j the reader takes the bone from j to its
// `aim_child` in both rest poses and a correction rotation C_j = rotation_between(canonical
// bone, BVH bone); then world_smplx[j] = world_bvh[j] * C_j, so every posed bone points where
// the BVH's posed bone points. Leaves (feet, head, finger tips: aim_child -1) take their parent's
// correction. The table says which bone aims each joint; the angles come from each file's
// OFFSETs, so the correction fits whichever character was exported.
//
// Limitation: C_j is the shortest-arc rotation between two bone directions, so it fixes where
// each bone points but not its twist about its own axis. An OFFSET says nothing about the rest
// pose's roll, so a character whose rest-pose joint frames are rolled about the bone relative to
// SMPL-X's (e.g. a forearm or thumb rest frame rotated about the bone) keeps that roll: bones
// aim right, but the twist of each segment (and so the plane its children bend in, and a
// skinned mesh's roll around the bone) can be off by the rest poses' roll difference. Fixing
// that needs a second reference per joint (a rest-pose up vector or the rigged mesh), which BVH
// does not carry.
#pragma once

namespace t2mx::data {

struct MixamoJoint {
  const char* mixamo_name;  // without the "mixamorig:" (or "mixamorigN:") prefix
  int smplx_joint;          // SMPL-X joint index (runtime/motion/skeleton.h)
  int aim_child;            // SMPL-X joint whose rest position aims this joint's bone, or -1
};

// Every mapped joint: pelvis, legs, spine, neck, head, arms and all 30 finger joints. SMPL-X's
// jaw and eyes have no Mixamo counterpart and stay at rest.
extern const MixamoJoint kMixamoJoints[];
extern const int kNumMixamoJoints;

// `name` with any namespace prefix up to the last ':' removed ("mixamorig:LeftArm" -> "LeftArm").
const char* strip_joint_namespace(const char* name);

}  // namespace t2mx::data
