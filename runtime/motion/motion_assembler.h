// T2M-X features -> SMPL-X parameters, one frame at a time (the runtime direction; the inverse
// of feature_encoder.h). This is the MotionAssembler of ARCHITECTURE.md:
// - the root is integrated as HumanML3D's recover_from_ric does: the yaw steps accumulate, each
//   XZ step is turned from the next frame's heading frame into the world, and summed; the first
//   frame is at the origin facing +Z and the floor is y = 0;
// - 6D rotations are recovered by Gram-Schmidt;
// - the upper body (spine, neck, head, arms), hands and jaw take the predicted rotations;
// - the legs take rotations solved from the predicted positions (paper 3.4), so the feet land
//   where the positions put them: the root's pitch and roll (its whole orientation inside the
//   heading frame) from the predicted hips and spine1 around the pelvis; each of hips, knees and
//   ankles (1, 2, 4, 5, 7, 8) rotated by the smallest rotation that aims its bone from the
//   already-solved joint at the predicted child position, keeping the predicted 6D's twist
//   about the bone; the feet (10, 11) have no child in SMPL-X and keep their predicted 6D.
// The root's yaw comes from the root channels: its orientation is heading(yaw) * R, with R
// solved from the positions in the heading frame (R keeps any residual yaw the predicted hips
// show, so the legs hang where the positions say).
//
// Ownership: the assembler copies the canonical skeleton (a few hundred bytes) and holds the
// integrated root as its only state; it never allocates. One assembler per stream.
#pragma once

#include "runtime/core/status.h"
#include "runtime/motion/feature_layout.h"
#include "runtime/motion/root_integrator.h"
#include "runtime/motion/skeleton.h"
#include "runtime/motion/smplx_sequence.h"

namespace t2mx::motion {

struct AssemblerOptions {
  // true: legs from predicted positions (paper 3.4). false: legs from the predicted 6D too
  // (the root's pitch and roll still come from positions: the features hold no root rotation).
  bool legs_from_positions = true;
};

class MotionAssembler {
 public:
  explicit MotionAssembler(const Skeleton& canonical, const AssemblerOptions& options = {});

  // Starts a new motion at the origin facing +Z.
  void reset();

  // Reconstructs the next frame. `body` has 260 values; `hand` (180) and `face` (56) may be
  // null (hand / jaw rotations then identity, expression 0). Writes every field of `out`
  // (eyes identity, expression past 50 zero). If `local_rotations` is not null it also receives
  // the 55 parent-relative rotation matrices (row-major; [0] is the global orientation), so a
  // rig can skip Rodrigues. Non-finite input is an error and leaves the state unchanged.
  Status assemble_frame(const float* body, const float* hand, const float* face, SmplxFrame* out,
                        float (*local_rotations)[9] = nullptr);

  // Heading (yaw about +Y, radians) and root XZ the next frame will start from.
  float next_heading() const { return root_.heading(); }
  float next_root_x() const { return root_.x(); }
  float next_root_z() const { return root_.z(); }

 private:
  Skeleton skeleton_;
  AssemblerOptions options_;
  RootIntegrator root_;
};

// Whole-sequence convenience: reconstructs `num_frames` frames from row-major feature buffers
// (hand / face may be null) into `out` (caller-owned, num_frames entries).
Status assemble_sequence(const Skeleton& canonical, const AssemblerOptions& options,
                         const float* body, const float* hand, const float* face, int num_frames,
                         SmplxFrame* out);

}  // namespace t2mx::motion
