// The double-precision reference forward pass (see smplx_reference.h), step by step in the
// order of smplx's lbs(): blend shapes, joint regression, pose blend shapes, kinematic chain,
// skinning, translation.
#include "tests/rig/smplx_reference.h"

#include <Eigen/Dense>

#include "runtime/motion/skeleton.h"

namespace t2mx::rig::testing {

ReferenceOutput smplx_reference_forward(const DenseRig& rig, const std::vector<double>& betas,
                                        const std::vector<double>& expression,
                                        const std::vector<double>& full_pose,
                                        const double translation[3]) {
  const int V = rig.num_vertices;
  const int K = rig.num_shape + rig.num_expression;
  constexpr int kJoints = motion::kNumJoints;
  std::vector<double> coefficients(K, 0.0);
  for (int k = 0; k < rig.num_shape; ++k) coefficients[k] = betas[k];
  for (int k = 0; k < rig.num_expression; ++k) coefficients[rig.num_shape + k] = expression[k];

  // v_shaped = v_template + shapedirs . [betas; expression]
  std::vector<Eigen::Vector3d> shaped(V);
  for (int v = 0; v < V; ++v) {
    for (int c = 0; c < 3; ++c) {
      double value = rig.template_vertices[v * 3 + c];
      for (int k = 0; k < K; ++k) value += rig.shapedirs[(v * 3 + c) * K + k] * coefficients[k];
      shaped[v][c] = value;
    }
  }
  // J = J_regressor . v_shaped
  std::vector<Eigen::Vector3d> rest(kJoints, Eigen::Vector3d::Zero());
  for (int j = 0; j < kJoints; ++j) {
    for (int v = 0; v < V; ++v) rest[j] += rig.joint_regressor[j * V + v] * shaped[v];
  }
  // R = Rodrigues(pose)
  std::vector<Eigen::Matrix3d> local(kJoints);
  for (int j = 0; j < kJoints; ++j) {
    const Eigen::Vector3d axis_angle(full_pose[j * 3], full_pose[j * 3 + 1], full_pose[j * 3 + 2]);
    const double angle = axis_angle.norm();
    local[j] = angle < 1e-12 ? Eigen::Matrix3d::Identity()
                             : Eigen::AngleAxisd(angle, axis_angle / angle).toRotationMatrix();
  }
  // v_posed = v_shaped + posedirs . (R[1:] - I).flatten()
  std::vector<Eigen::Vector3d> posed = shaped;
  if (!rig.posedirs.empty()) {
    std::vector<double> feature(486);
    for (int j = 1; j < kJoints; ++j) {
      const Eigen::Matrix3d d = local[j] - Eigen::Matrix3d::Identity();
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) feature[(j - 1) * 9 + r * 3 + c] = d(r, c);
      }
    }
    for (int v = 0; v < V; ++v) {
      for (int c = 0; c < 3; ++c) {
        double offset = 0.0;
        for (int f = 0; f < 486; ++f) offset += rig.posedirs[(v * 3 + c) * 486 + f] * feature[f];
        posed[v][c] += offset;
      }
    }
  }
  // Rigid transforms down the tree: G_j = G_parent [R_j | J_j - J_parent].
  std::vector<Eigen::Matrix4d> global(kJoints);
  for (int j = 0; j < kJoints; ++j) {
    Eigen::Matrix4d relative = Eigen::Matrix4d::Identity();
    relative.block<3, 3>(0, 0) = local[j];
    const int parent = motion::kSmplxParents[j];
    relative.block<3, 1>(0, 3) = parent < 0 ? rest[j] : Eigen::Vector3d(rest[j] - rest[parent]);
    global[j] = parent < 0 ? relative : Eigen::Matrix4d(global[parent] * relative);
  }
  ReferenceOutput out;
  const Eigen::Vector3d shift(translation[0], translation[1], translation[2]);
  for (int j = 0; j < kJoints; ++j) {
    const Eigen::Vector3d position = global[j].block<3, 1>(0, 3) + shift;
    out.joints.insert(out.joints.end(), {position[0], position[1], position[2]});
  }
  // A = G - G [J; 0]; v = sum_j w_j A_j [v_posed; 1] + translation
  std::vector<Eigen::Matrix4d> skinning(kJoints);
  for (int j = 0; j < kJoints; ++j) {
    skinning[j] = global[j];
    skinning[j].block<3, 1>(0, 3) -= global[j].block<3, 3>(0, 0) * rest[j];
  }
  for (int v = 0; v < V; ++v) {
    Eigen::Matrix4d blended = Eigen::Matrix4d::Zero();
    for (int j = 0; j < kJoints; ++j) blended += rig.weights[v * kJoints + j] * skinning[j];
    const Eigen::Vector4d moved = blended * posed[v].homogeneous();
    const Eigen::Vector3d position = moved.head<3>() + shift;
    out.vertices.insert(out.vertices.end(), {position[0], position[1], position[2]});
  }
  return out;
}

}  // namespace t2mx::rig::testing
