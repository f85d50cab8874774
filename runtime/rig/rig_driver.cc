// RigDriver: workspace layout, shape setting and the per-frame forward pass (see rig_driver.h).
#include "runtime/rig/rig_driver.h"

#include <cmath>
#include <cstring>

#include "runtime/motion/forward_kinematics.h"
#include "runtime/rig/shaped_joints.h"
#include "runtime/rig/skinning_kernels.h"

namespace t2mx::rig {
namespace {

std::size_t round_up(std::size_t bytes) {
  return (bytes + RigDriver::kWorkspaceAlignment - 1) / RigDriver::kWorkspaceAlignment *
         RigDriver::kWorkspaceAlignment;
}

bool uses_correctives(const Rig& rig, const RigDriverOptions& options) {
  return options.skin_vertices && options.pose_correctives && rig.num_joint_correctives() > 0;
}

// Byte offsets of every buffer inside the workspace; one function serves sizing and binding.
struct WorkspaceLayout {
  std::size_t shaped_vertices = 0, posed_vertices = 0, corrective_offsets = 0;
  std::size_t shaped_joints = 0, frame_joints = 0, local_rotations = 0, transforms = 0;
  std::size_t total = 0;

  WorkspaceLayout(const Rig& rig, const RigDriverOptions& options) {
    const std::size_t mesh =
        options.skin_vertices ? std::size_t{rig.num_vertices()} * 3 * sizeof(float) : 0;
    std::size_t at = 0;
    auto take = [&at](std::size_t bytes) {
      const std::size_t offset = at;
      at += round_up(bytes);
      return offset;
    };
    shaped_vertices = take(mesh);
    posed_vertices = take(mesh);
    corrective_offsets = take(uses_correctives(rig, options) ? mesh : 0);
    shaped_joints = take(motion::kNumJoints * 3 * sizeof(float));
    frame_joints = take(motion::kNumJoints * 3 * sizeof(float));
    local_rotations = take(motion::kNumJoints * 9 * sizeof(float));
    transforms = take(motion::kNumJoints * 16 * sizeof(float));
    total = at;
  }
};

bool all_finite(const float* values, std::size_t count) {
  for (std::size_t i = 0; i < count; ++i) {
    if (!std::isfinite(values[i])) return false;
  }
  return true;
}

}  // namespace

std::size_t RigDriver::workspace_bytes(const Rig& rig, const RigDriverOptions& options) {
  return WorkspaceLayout(rig, options).total;
}

std::size_t RigDriver::vertex_floats(const Rig& rig, const RigDriverOptions& options) {
  return options.skin_vertices ? std::size_t{rig.num_vertices()} * 3 : 0;
}

Result<RigDriver> RigDriver::create(const Rig& rig, const RigDriverOptions& options,
                                    void* workspace, std::size_t workspace_size) {
  const WorkspaceLayout layout(rig, options);
  if (workspace == nullptr || workspace_size < layout.total) {
    return Status::error(StatusCode::kInvalidArgument,
                         "rig driver: argument 'workspace' holds %zu bytes, needs %zu",
                         workspace == nullptr ? std::size_t{0} : workspace_size, layout.total);
  }
  if (reinterpret_cast<std::uintptr_t>(workspace) % kWorkspaceAlignment != 0) {
    return Status::error(StatusCode::kInvalidArgument,
                         "rig driver: argument 'workspace' must be aligned to %zu bytes",
                         kWorkspaceAlignment);
  }
  auto* base = static_cast<std::uint8_t*>(workspace);
  RigDriver driver;
  driver.rig_ = &rig;
  driver.options_ = options;
  if (options.skin_vertices) {
    driver.shaped_vertices_ = reinterpret_cast<float*>(base + layout.shaped_vertices);
    driver.posed_vertices_ = reinterpret_cast<float*>(base + layout.posed_vertices);
  }
  if (uses_correctives(rig, options)) {
    driver.corrective_offsets_ = reinterpret_cast<float*>(base + layout.corrective_offsets);
  }
  driver.shaped_joints_ = reinterpret_cast<float*>(base + layout.shaped_joints);
  driver.frame_joints_ = reinterpret_cast<float*>(base + layout.frame_joints);
  driver.local_rotations_ = reinterpret_cast<float(*)[9]>(base + layout.local_rotations);
  driver.transforms_ = reinterpret_cast<float(*)[16]>(base + layout.transforms);
  T2MX_RETURN_IF_ERROR(driver.set_shape(nullptr, 0));
  return Result<RigDriver>(std::move(driver));
}

Status RigDriver::set_shape(const float* betas, std::uint32_t num_betas) {
  if (num_betas > 0 && betas == nullptr) {
    return Status::error(StatusCode::kInvalidArgument, "rig driver: argument 'betas' is null");
  }
  const BlendShapeView& shape = rig_->shape();
  const std::uint32_t used = num_betas < shape.num_components ? num_betas : shape.num_components;
  if (!all_finite(betas, used)) {
    return Status::error(StatusCode::kInvalidArgument,
                         "rig driver: argument 'betas' is not finite");
  }
  shaped_rest_joints(*rig_, betas, used, shaped_joints_);
  if (options_.skin_vertices) {
    std::memcpy(shaped_vertices_, rig_->template_vertices(),
                std::size_t{rig_->num_vertices()} * 3 * sizeof(float));
    add_blend_shapes(shape, betas, used, shaped_vertices_);
  }
  return Status::success();
}

Status RigDriver::pose(const RigFrame& frame, RigJoints* joints, float* vertices,
                       std::size_t vertex_capacity) {
  if (frame.full_pose == nullptr || !all_finite(frame.full_pose, motion::kNumJoints * 3) ||
      !all_finite(frame.translation, 3)) {
    return Status::error(StatusCode::kInvalidArgument,
                         "rig driver: argument 'full_pose' (or 'translation') is null or not "
                         "finite");
  }
  const BlendShapeView& expression = rig_->expression();
  const std::uint32_t num_expression = frame.num_expression < expression.num_components
                                           ? frame.num_expression
                                           : expression.num_components;
  if (num_expression > 0 &&
      (frame.expression == nullptr || !all_finite(frame.expression, num_expression))) {
    return Status::error(StatusCode::kInvalidArgument,
                         "rig driver: argument 'expression' is null or not finite");
  }
  if (joints == nullptr) {
    return Status::error(StatusCode::kInvalidArgument, "rig driver: argument 'joints' is null");
  }
  const std::size_t needed = vertex_floats(*rig_, options_);
  if (needed > 0 && (vertices == nullptr || vertex_capacity < needed)) {
    return Status::error(StatusCode::kInvalidArgument,
                         "rig driver: argument 'vertices' holds %zu floats, needs %zu",
                         vertices == nullptr ? std::size_t{0} : vertex_capacity, needed);
  }

  // J = J_shaped + J_expressiondirs expression.
  std::memcpy(frame_joints_, shaped_joints_, motion::kNumJoints * 3 * sizeof(float));
  for (std::uint32_t k = 0; k < num_expression; ++k) {
    const float weight = frame.expression[k];
    if (weight == 0.0f) continue;
    const float* dirs = rig_->joint_expression_dirs() + std::size_t{k} * motion::kNumJoints * 3;
    for (int i = 0; i < motion::kNumJoints * 3; ++i) frame_joints_[i] += weight * dirs[i];
  }
  motion::Skeleton skeleton;
  std::memcpy(skeleton.rest_joints, frame_joints_, sizeof skeleton.rest_joints);

  motion::pose_to_local_rotations(reinterpret_cast<const float(*)[3]>(frame.full_pose),
                                  local_rotations_);
  motion::forward_kinematics(skeleton, local_rotations_, frame.translation, joints->world_rotations,
                             joints->world_positions);
  if (!options_.skin_vertices) return Status::success();

  const std::size_t mesh_floats = std::size_t{rig_->num_vertices()} * 3;
  std::memcpy(posed_vertices_, shaped_vertices_, mesh_floats * sizeof(float));
  add_blend_shapes(expression, frame.expression, num_expression, posed_vertices_);
  if (corrective_offsets_ != nullptr) {
    std::memset(corrective_offsets_, 0, mesh_floats * sizeof(float));
    for (int n = 0; n < rig_->num_joint_correctives(); ++n) {
      const JointCorrectiveView& corrective = rig_->joint_corrective(n);
      float feature[kCorrectiveFeaturesPerJoint];
      if (!pose_feature(local_rotations_[corrective.joint], feature)) continue;
      add_joint_corrective(corrective, feature, corrective_offsets_, rig_->num_vertices());
    }
    add_planar_offsets(corrective_offsets_, rig_->num_vertices(), posed_vertices_);
  }
  motion::skinning_transforms(skeleton, joints->world_rotations, joints->world_positions,
                              transforms_);
  linear_blend_skinning(rig_->skin_weights(), transforms_, posed_vertices_, rig_->num_vertices(),
                        vertices);
  return Status::success();
}

}  // namespace t2mx::rig
