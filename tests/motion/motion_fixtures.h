// Test fixtures for the motion suite: a plausible human rest skeleton (metres, Y up, facing
// +Z, left = +X, pelvis 0.95 m high, symmetric about x = 0) and generated SMPL-X motions
// (walking with yaw turns, arm swings, crouches, finger curls, jaw and expression) that keep
// every joint inside a human range. Deterministic for a given seed.
#pragma once

#include <cstdint>

#include "runtime/motion/skeleton.h"
#include "runtime/motion/smplx_sequence.h"

namespace t2mx::motion::testing {

Skeleton make_test_skeleton();

struct MotionRecipe {
  float walk_speed = 1.2f;   // m/s along the heading
  float turn_rate = 0.8f;    // peak yaw rate, rad/s (varies sinusoidally)
  float crouch = 0.0f;       // 0..1, depth of a slow crouch cycle
  float arm_swing = 0.5f;    // rad
  float finger_curl = 1.2f;  // rad, peak curl
  float lean = 0.15f;        // rad, pelvis pitch/roll amplitude
  float spine_twist = 1.0f;  // scale of the spine's yaw twist
  bool face = true;          // jaw and expression motion
};

// `frames` frames at `fps`; initial heading and position drawn from `seed`.
SmplxSequence make_motion(const MotionRecipe& recipe, int frames, float fps, std::uint32_t seed);

// The motion at time `seconds` (what make_motion samples), for resampling tests.
SmplxFrame motion_frame_at(const MotionRecipe& recipe, float seconds, std::uint32_t seed);

// Forward kinematics of one frame: world positions of all 55 joints and local rotations.
void pose_positions(const Skeleton& skeleton, const SmplxFrame& frame,
                    float positions[kNumJoints][3], float local_rotations[kNumJoints][9]);

}  // namespace t2mx::motion::testing
