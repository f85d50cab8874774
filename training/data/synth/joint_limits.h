// Joint limits of the synthetic benchmark: a human range for every SMPL-X joint, as a box on
// the joint's parent-relative rotation vector (axis-angle) expressed in the joint's limit frame.
//
// Frames: the T-pose of ARCHITECTURE.md (Y up, facing +Z, left = +X; arms along +-X, palms
// down, fingers along the arms). For every joint except the thumbs the limit frame is that
// T-pose frame, so for the left side x = flexion of hips (negative = thigh forward), knees
// (positive = bend), ankles, spine and neck (positive = bend forward); z of the left shoulder
// raises the arm (negative = arm down), y swings it forward (negative) or back; the left elbow
// flexes about -y and the left fingers about -z. Each thumb's frame is its own flexion axis,
// its direction and their cross product. Right-side limits are the left ones mirrored across
// the YZ plane (a rotation vector (x, y, z) mirrors to (x, -y, -z)), so both sides share one
// table. The root (joint 0) is limited in tilt only (its yaw is free).
//
// A box on the rotation vector is convex: a linear blend of two poses inside it stays inside,
// which is why the generator builds and blends poses as rotation vectors.
#pragma once

#include "runtime/motion/skeleton.h"
#include "runtime/motion/smplx_sequence.h"

namespace t2mx::synth {

// Limit of one joint: c_k = axes[k] . rotation_vector must lie in [lower[k], upper[k]].
struct JointLimit {
  float axes[3][3];
  float lower[3];
  float upper[3];
};

// The limit of joint 1..54 (joint 0 has tilt_limit instead). Lives for the program.
const JointLimit& joint_limit(int joint);
// Largest tilt of the root (angle between its up axis and world +Y), radians.
constexpr float kRootTiltLimit = 0.6f;

// The flexion axis (in the T-pose frame) of the left or right thumb's joints: the axis about
// which a positive angle curls the thumb across the palm.
void thumb_flexion_axis(bool left, float axis[3]);

// True when `rotation_vector` of `joint` (1..54) is inside its limit, with `slack` radians of
// tolerance on every bound.
bool within_limit(int joint, const float rotation_vector[3], float slack = 0.0f);
// Moves `rotation_vector` into the limit of `joint` (clamps each limit-frame component).
void clamp_to_limit(int joint, float rotation_vector[3]);

// Clamps every joint of a frame (root tilt excepted) into its limit. Used after jitter.
void clamp_frame_to_limits(motion::SmplxFrame* frame);

// The first joint of `frame` (1..54) outside its limit by more than `slack`, or -1; `worst`
// (optional) receives how far outside, in radians.
int first_joint_outside_limits(const motion::SmplxFrame& frame, float slack, float* worst);

}  // namespace t2mx::synth
