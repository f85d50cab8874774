// Rendering a plan (motion_plan.h) into SMPL-X parameters at 30 fps on a canonical skeleton.
//
// Body: each frame's pose comes from the active action (body_actions.h) or the idle base pose,
// plus breathing. The root's yaw integrates the actions' yaw rates from 0 (the motion starts
// facing +Z with the pelvis over the origin). The root translation follows from the legs,
// computed by forward kinematics on `skeleton`:
// - horizontally, the stance foot stays planted: between two grounded frames the root moves by
//   exactly the opposite of the lowest foot joint's motion relative to the root, so walking
//   speed is step length times cadence, turns pivot on the stance foot and nothing slides or
//   teleports; in the flight phase of a jump the root keeps its horizontal position;
// - vertically, the lowest foot joint (ankles 7, 8, toes 10, 11) sits at its rest height (the
//   floor contact height of the skeleton), plus the ballistic lift of a jump in flight.
// Hands: the active gesture blended in and out of the relaxed hand over 0.2 s (hand_gestures.h).
// Face: the active expression's pattern (face_expressions.h) with 0.3 s onsets and offsets.
// A part the subset does not carry is a placeholder: zeros for hands and face, the standing base
// pose (still) for the body.
#pragma once

#include <cstdint>
#include <vector>

#include "runtime/motion/skeleton.h"
#include "runtime/motion/smplx_sequence.h"
#include "training/data/synth/motion_plan.h"

namespace t2mx::synth {

// The height of the floor contact of `skeleton`: its lowest foot joint's rest height.
float floor_contact_height(const motion::Skeleton& skeleton);

// The foot joints whose lowest one touches the floor.
constexpr int kFootJoints[4] = {7, 8, 10, 11};

struct RenderedMotion {
  motion::SmplxSequence sequence;      // 30 fps, 50 expression coefficients, 10 zero betas
  std::vector<std::uint8_t> airborne;  // per frame: 1 in the flight phase of a jump
};

// Renders `plan` for a subset carrying the parts `body`, `hand`, `face`. `skeleton` is borrowed
// for the call.
RenderedMotion render_plan(const SynthPlan& plan, bool body, bool hand, bool face,
                           const motion::Skeleton& skeleton);

}  // namespace t2mx::synth
