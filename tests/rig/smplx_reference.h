// A double-precision SMPL-X forward pass written independently of the runtime (dense matrices,
// Eigen, its own Rodrigues and kinematic chain), as vchoutas/smplx's lbs() computes it. The rig
// tests compare RigDriver against it.
#pragma once

#include <vector>

namespace t2mx::rig::testing {

// A rig in SMPL-X's own dense layouts, double precision.
struct DenseRig {
  int num_vertices = 0;
  int num_shape = 0;
  int num_expression = 0;
  std::vector<double> template_vertices;  // (V, 3)
  std::vector<double> shapedirs;          // (V, 3, num_shape + num_expression)
  std::vector<double> posedirs;           // (V, 3, 486), may be empty
  std::vector<double> joint_regressor;    // (55, V)
  std::vector<double> weights;            // (V, 55)
};

struct ReferenceOutput {
  std::vector<double> joints;    // (55, 3) world positions
  std::vector<double> vertices;  // (V, 3)
};

// betas: num_shape values; expression: num_expression values; full_pose 55 x 3 axis-angle;
// translation 3.
ReferenceOutput smplx_reference_forward(const DenseRig& rig, const std::vector<double>& betas,
                                        const std::vector<double>& expression,
                                        const std::vector<double>& full_pose,
                                        const double translation[3]);

}  // namespace t2mx::rig::testing
