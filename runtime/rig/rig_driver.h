// RigDriver: poses a Rig frame by frame, exactly as SMPL-X's forward pass (REFERENCE.md):
//   v_shaped = template + shapedirs [betas; expression]
//   J        = J_regressor v_shaped        (precomputed per component at load: 55 x 3 x K)
//   v_posed  = v_shaped + posedirs (R[1:] - I)
//   G        = rigid transforms down the tree; A = G - G [J; 0]
//   v        = sum_j w_j A_j [v_posed; 1] + translation
// Output: the 55 joints' world rotations and positions, and optionally the skinned vertices
// (for engines that skin on the CPU).
//
// Size first, then memory, then run: workspace_bytes() says how much memory a driver needs;
// create() binds the caller's buffer (e.g. a span of the session arena); set_shape() and pose()
// only compute, with no heap allocation.
//
// Ownership: the driver borrows the Rig and the workspace; both must outlive it. It owns
// nothing and frees nothing. One driver per thread (pose() writes its workspace); many drivers
// may share one Rig.
#pragma once

#include <cstddef>
#include <cstdint>

#include "runtime/core/result.h"
#include "runtime/motion/skeleton.h"
#include "runtime/rig/rig.h"

namespace t2mx::rig {

struct RigDriverOptions {
  // Compute the skinned mesh (otherwise only joints: no mesh-sized memory, no mesh pass).
  bool skin_vertices = true;
  // Apply the pose correctives when the rig has them (only matters with skin_vertices).
  bool pose_correctives = true;
};

// One frame of SMPL-X parameters. Pointers are borrowed for the call only.
struct RigFrame {
  // 55 x 3 axis-angle rotations in radians, parent-relative, SMPL-X full-pose order (global
  // orientation, 21 body, jaw, left eye, right eye, 15 left hand, 15 right hand). Required.
  const float* full_pose = nullptr;
  // Expression coefficients; those beyond the rig's expression().num_components are ignored
  // (null or 0 = neutral face).
  const float* expression = nullptr;
  std::uint32_t num_expression = 0;
  // Added to every joint and vertex after posing, metres.
  float translation[3] = {0.0f, 0.0f, 0.0f};
};

// Joint output of one frame: world frame, metres, rotations 3x3 row-major (motion/rotation.h).
struct RigJoints {
  float world_rotations[motion::kNumJoints][9];
  float world_positions[motion::kNumJoints][3];
};

class RigDriver {
 public:
  // Alignment the workspace must have.
  static constexpr std::size_t kWorkspaceAlignment = 64;

  // Bytes of workspace create() needs for this rig and these options.
  static std::size_t workspace_bytes(const Rig& rig, const RigDriverOptions& options);
  // Floats pose() writes to `vertices`: num_vertices x 3 when skinning, else 0.
  static std::size_t vertex_floats(const Rig& rig, const RigDriverOptions& options);

  // Binds `workspace` (at least workspace_bytes(), aligned to kWorkspaceAlignment) and sets
  // zero shape. Errors: kInvalidArgument naming 'workspace' when it is null, too small or
  // misaligned.
  static Result<RigDriver> create(const Rig& rig, const RigDriverOptions& options, void* workspace,
                                  std::size_t workspace_size);

  // Sets the body shape: the first `num_betas` shape coefficients (those beyond the rig's
  // shape().num_components are ignored; missing ones are zero). Costs one pass over the mesh per
  // non-zero beta when skinning; call it when the shape changes, not per frame.
  // Errors: kInvalidArgument naming 'betas' (null with num_betas > 0, or not finite).
  Status set_shape(const float* betas, std::uint32_t num_betas);

  // Poses one frame into `joints` and, when skinning, into `vertices` (vertex_floats() floats,
  // (num_vertices, 3)). Errors: kInvalidArgument naming 'full_pose', 'expression', 'joints' or
  // 'vertices' (null, too small, or non-finite input).
  Status pose(const RigFrame& frame, RigJoints* joints, float* vertices,
              std::size_t vertex_capacity);

  // The shaped rest joints (55 x 3) of the current betas with neutral expression.
  const float* shaped_joints() const { return shaped_joints_; }
  const Rig& rig() const { return *rig_; }
  const RigDriverOptions& options() const { return options_; }

 private:
  RigDriver() = default;

  const Rig* rig_ = nullptr;
  RigDriverOptions options_;
  // Workspace views (all inside the caller's buffer).
  float* shaped_vertices_ = nullptr;     // template + shape blend (V x 3), set by set_shape
  float* posed_vertices_ = nullptr;      // + expression + correctives, per frame (V x 3)
  float* corrective_offsets_ = nullptr;  // planar (3, V) pose-corrective offsets, per frame
  float* shaped_joints_ = nullptr;       // 55 x 3, set by set_shape
  float* frame_joints_ = nullptr;        // 55 x 3, + expression, per frame
  float (*local_rotations_)[9] = nullptr;
  float (*transforms_)[16] = nullptr;
};

}  // namespace t2mx::rig
