// Rig + SMPL-X sequence -> exporter inputs, and the one-call export by format.
#include "runtime/export/motion_export.h"

#include <algorithm>
#include <cstring>

#include "runtime/export/bvh.h"
#include "runtime/export/file_suffix.h"
#include "runtime/export/gltf.h"
#include "runtime/export/smplx_motion_files.h"
#include "runtime/motion/forward_kinematics.h"
#include "runtime/motion/rotation.h"
#include "runtime/rig/shaped_joints.h"
#include "schemas/t2mx_rig_generated.h"

namespace t2mx::exporter {
namespace {

std::size_t used_betas(const rig::Rig& rig, const std::vector<float>& betas) {
  return std::min<std::size_t>(betas.size(), rig.shape().num_components);
}

}  // namespace

void pelvis_rest_from_rig(const rig::Rig& rig, const std::vector<float>& betas, float pelvis[3]) {
  float joints[motion::kNumJoints * 3];
  rig::shaped_rest_joints(rig, betas.data(), static_cast<std::uint32_t>(betas.size()), joints);
  for (int k = 0; k < 3; ++k) pelvis[k] = joints[k];
}

ExportSkeleton skeleton_from_rest(const motion::Skeleton& rest) {
  ExportSkeleton s;
  for (int j = 0; j < motion::kNumJoints; ++j) {
    s.names.push_back(motion::kSmplxJointNames[j]);
    s.parents.push_back(motion::kSmplxParents[j]);
    s.rest_positions.push_back(
        {rest.rest_joints[j][0], rest.rest_joints[j][1], rest.rest_joints[j][2]});
  }
  return s;
}

ExportSkeleton skeleton_from_rig(const rig::Rig& rig, const std::vector<float>& betas) {
  motion::Skeleton rest;
  rig::shaped_rest_joints(rig, betas.data(), static_cast<std::uint32_t>(betas.size()),
                          &rest.rest_joints[0][0]);
  return skeleton_from_rest(rest);
}

Result<ExportAnimation> animation_from_sequence(const motion::SmplxSequence& sequence) {
  T2MX_RETURN_IF_ERROR(motion::validate_sequence(sequence.view()));
  if (sequence.frames.empty()) {
    return Status::error(StatusCode::kInvalidArgument, "motion has no frames to export");
  }
  ExportAnimation a;
  a.fps = sequence.fps;
  a.num_frames = static_cast<int>(sequence.frames.size());
  a.local_rotations.resize(sequence.frames.size() * motion::kNumJoints * 9);
  a.root_translations.resize(sequence.frames.size() * 3);
  for (std::size_t f = 0; f < sequence.frames.size(); ++f) {
    float full[motion::kNumJoints][3];
    motion::frame_to_full_pose(sequence.frames[f], full);
    motion::pose_to_local_rotations(
        full, reinterpret_cast<float(*)[9]>(&a.local_rotations[f * motion::kNumJoints * 9]));
    std::memcpy(&a.root_translations[f * 3], sequence.frames[f].translation, 3 * sizeof(float));
  }
  return a;
}

Result<ExportMesh> mesh_from_rig(const rig::Rig& rig, const motion::SmplxSequence& sequence) {
  if (rig.faces() == nullptr || rig.num_faces() == 0) {
    return Status::error(StatusCode::kInvalidFile,
                         "rig '%s' has no faces: nothing to export as a mesh",
                         rig.file().name() != nullptr ? rig.file().name()->c_str() : "?");
  }
  const std::size_t v = rig.num_vertices();
  ExportMesh m;
  m.positions.assign(rig.template_vertices(), rig.template_vertices() + v * 3);
  const rig::BlendShapeView& shape = rig.shape();
  for (std::size_t b = 0; b < used_betas(rig, sequence.betas); ++b) {
    for (std::size_t i = 0; i < shape.support_size; ++i) {
      std::size_t vertex = shape.vertices != nullptr ? shape.vertices[i] : i;
      for (std::size_t k = 0; k < 3; ++k) {
        m.positions[vertex * 3 + k] +=
            sequence.betas[b] * shape.deltas[(b * shape.support_size + i) * 3 + k];
      }
    }
  }
  m.indices.assign(rig.faces(), rig.faces() + static_cast<std::size_t>(rig.num_faces()) * 3);
  // Skin: the 4 largest weights of each CSR row, renormalised.
  const rig::SparseRowsView& skin = rig.skin_weights();
  m.joints.assign(v * 4, 0);
  m.weights.assign(v * 4, 0.0f);
  for (std::size_t i = 0; i < v; ++i) {
    std::vector<std::pair<float, std::uint32_t>> row;
    for (std::uint32_t e = skin.row_offsets[i]; e < skin.row_offsets[i + 1]; ++e) {
      row.push_back({skin.values[e], skin.columns[e]});
    }
    std::sort(row.begin(), row.end(),
              [](const auto& a, const auto& b) { return a.first > b.first; });
    row.resize(std::min<std::size_t>(row.size(), 4));
    float sum = 0.0f;
    for (const auto& r : row) sum += r.first;
    for (std::size_t k = 0; k < row.size(); ++k) {
      m.joints[i * 4 + k] = static_cast<std::uint16_t>(row[k].second);
      m.weights[i * 4 + k] = sum > 0.0f ? row[k].first / sum : (k == 0 ? 1.0f : 0.0f);
    }
    if (row.empty()) m.weights[i * 4] = 1.0f;  // the loader forbids empty rows; stay safe
  }
  // Expression morph targets.
  const rig::BlendShapeView& expression = rig.expression();
  const std::size_t targets = std::min<std::size_t>(
      expression.num_components, static_cast<std::size_t>(sequence.num_expression));
  const auto* names =
      rig.file().expression() != nullptr ? rig.file().expression()->component_names() : nullptr;
  for (std::size_t t = 0; t < targets; ++t) {
    ExportMorphTarget target;
    target.name = names != nullptr && t < names->size()
                      ? names->Get(static_cast<flatbuffers::uoffset_t>(t))->str()
                      : "expression" + std::to_string(t);
    target.deltas.assign(v * 3, 0.0f);
    for (std::size_t i = 0; i < expression.support_size; ++i) {
      std::size_t vertex = expression.vertices != nullptr ? expression.vertices[i] : i;
      for (std::size_t k = 0; k < 3; ++k) {
        target.deltas[vertex * 3 + k] =
            expression.deltas[(t * expression.support_size + i) * 3 + k];
      }
    }
    m.morph_targets.push_back(std::move(target));
  }
  if (targets > 0) {
    for (const motion::SmplxFrame& frame : sequence.frames) {
      m.morph_weights.insert(m.morph_weights.end(), frame.expression, frame.expression + targets);
    }
  }
  return m;
}

Result<ExportFormat> export_format_for_path(const std::string& path) {
  if (ends_with(path, ".glb")) return ExportFormat::kGlb;
  if (ends_with(path, ".bvh")) return ExportFormat::kBvh;
  if (ends_with(path, ".npz")) return ExportFormat::kAmass;
  if (ends_with(path, ".npy")) return ExportFormat::kMotionX;
  return Status::error(
      StatusCode::kInvalidArgument,
      "'%s': unknown output type (use .glb, .bvh, .npz (AMASS) or .npy (Motion-X))", path.c_str());
}

Status export_motion(const motion::SmplxSequence& sequence, const rig::Rig* rig,
                     ExportFormat format, const std::string& path,
                     const MotionExportOptions& options) {
  float pelvis[3] = {0.0f, 0.0f, 0.0f};
  if (rig != nullptr) pelvis_rest_from_rig(*rig, sequence.betas, pelvis);
  switch (format) {
    case ExportFormat::kAmass:
      return write_smplx_motion_file(path.c_str(), sequence, SmplxFileLayout::kAmass, pelvis,
                                     options.gender);
    case ExportFormat::kT2mx:
      return write_smplx_motion_file(path.c_str(), sequence, SmplxFileLayout::kT2mx, pelvis);
    case ExportFormat::kMotionX:
      return write_smplx_motion_file(path.c_str(), sequence, SmplxFileLayout::kMotionX, pelvis);
    case ExportFormat::kBvh:
    case ExportFormat::kGlb:
      break;
  }
  if (rig == nullptr) {
    return Status::error(StatusCode::kInvalidArgument, "'%s': BVH and glTF export need a rig",
                         path.c_str());
  }
  ExportSkeleton skeleton = skeleton_from_rig(*rig, sequence.betas);
  T2MX_ASSIGN_OR_RETURN(ExportAnimation animation, animation_from_sequence(sequence));
  if (format == ExportFormat::kBvh) {
    BvhWriteOptions bvh;
    bvh.units_per_metre = options.bvh_units_per_metre;
    T2MX_ASSIGN_OR_RETURN(BvhMotion motion, make_bvh_motion(skeleton, animation, bvh));
    return write_bvh_file(path.c_str(), motion);
  }
  Result<ExportMesh> mesh = mesh_from_rig(*rig, sequence);
  // A rig without faces still exports its skeleton and animation.
  return write_glb_file(path.c_str(), skeleton, animation, mesh.ok() ? &mesh.value() : nullptr);
}

}  // namespace t2mx::exporter
