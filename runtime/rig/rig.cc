// Loading a .t2mxrig: flatbuffers Verifier, semantic check, views into the buffer, and the
// joint regression of the template and of every blend-shape component (done once here so a
// frame costs 55 x 3 x components instead of a pass over the mesh).
#include "runtime/rig/rig.h"

#include <cstring>
#include <new>
#include <utility>

#include "schemas/t2mx_rig_generated.h"

namespace t2mx::rig {
namespace {

namespace fb = ::t2mx::schema::rig;

template <typename T>
const T* data_or_null(const flatbuffers::Vector<T>* vector) {
  return (vector == nullptr || vector->size() == 0) ? nullptr : vector->data();
}

SparseRowsView view_of(const fb::SparseRows* matrix, std::uint32_t rows) {
  SparseRowsView view;
  view.rows = rows;
  view.row_offsets = matrix->row_offsets()->data();
  view.columns = data_or_null(matrix->columns());
  view.values = data_or_null(matrix->values());
  return view;
}

BlendShapeView view_of(const fb::BlendShapes* basis, std::uint32_t num_vertices) {
  BlendShapeView view;
  if (basis == nullptr || basis->num_components() == 0) return view;
  view.num_components = basis->num_components();
  view.vertices = data_or_null(basis->vertices());
  view.support_size = view.vertices == nullptr ? num_vertices : basis->vertices()->size();
  view.deltas = basis->deltas()->data();
  return view;
}

std::unique_ptr<float[]> allocate_floats(std::size_t count) {
  return std::unique_ptr<float[]>(new (std::nothrow) float[count == 0 ? 1 : count]());
}

// out[k][j][c] = sum over the regressor row j of weight * deltas[k][vertex][c], for a basis
// whose support may be a subset of the vertices (support_slot maps vertex -> support index).
void regress_basis(const SparseRowsView& regressor, const BlendShapeView& basis,
                   const std::int32_t* support_slot, float* out) {
  const std::size_t stride = static_cast<std::size_t>(basis.support_size) * 3;
  for (std::uint32_t k = 0; k < basis.num_components; ++k) {
    const float* deltas = basis.deltas + k * stride;
    for (int j = 0; j < motion::kNumJoints; ++j) {
      double sum[3] = {0.0, 0.0, 0.0};
      for (std::uint32_t n = regressor.row_offsets[j]; n < regressor.row_offsets[j + 1]; ++n) {
        const std::uint32_t vertex = regressor.columns[n];
        const std::int32_t slot =
            support_slot == nullptr ? static_cast<std::int32_t>(vertex) : support_slot[vertex];
        if (slot < 0) continue;
        for (int c = 0; c < 3; ++c) {
          sum[c] += static_cast<double>(regressor.values[n]) * deltas[slot * 3 + c];
        }
      }
      for (int c = 0; c < 3; ++c) {
        out[(k * motion::kNumJoints + j) * 3 + c] = static_cast<float>(sum[c]);
      }
    }
  }
}

Status regress_basis_checked(const SparseRowsView& regressor, const BlendShapeView& basis,
                             std::uint32_t num_vertices, const char* field,
                             std::unique_ptr<float[]>* out) {
  *out = allocate_floats(static_cast<std::size_t>(basis.num_components) * motion::kNumJoints * 3);
  if (*out == nullptr) {
    return Status::error(StatusCode::kOutOfMemory, "rig: no memory for the joint %s dirs", field);
  }
  if (basis.num_components == 0) return Status::success();
  std::unique_ptr<std::int32_t[]> support_slot;
  if (basis.vertices != nullptr) {
    support_slot.reset(new (std::nothrow) std::int32_t[num_vertices]);
    if (support_slot == nullptr) {
      return Status::error(StatusCode::kOutOfMemory, "rig: no memory for the %s support", field);
    }
    for (std::uint32_t v = 0; v < num_vertices; ++v) support_slot[v] = -1;
    for (std::uint32_t i = 0; i < basis.support_size; ++i) {
      support_slot[basis.vertices[i]] = static_cast<std::int32_t>(i);
    }
  }
  regress_basis(regressor, basis, support_slot.get(), out->get());
  return Status::success();
}

}  // namespace

Result<Rig> Rig::open(const char* path) {
  T2MX_ASSIGN_OR_RETURN(platform::MappedFile mapping, platform::MappedFile::open(path));
  const std::uint8_t* data = mapping.data();
  const std::size_t size = mapping.size();
  Result<Rig> rig = from_bytes(data, size);
  if (!rig.ok()) return rig.status().with_context("%s", path);
  rig->mapping_.emplace(std::move(mapping));  // the views point into the mapping, which stays put
  return rig;
}

Result<Rig> Rig::from_bytes(const std::uint8_t* data, std::size_t size) {
  if (data == nullptr || size == 0) {
    return Status::error(StatusCode::kInvalidArgument, "rig: argument 'data' is empty");
  }
  if (reinterpret_cast<std::uintptr_t>(data) % kArrayAlignment != 0) {
    return Status::error(StatusCode::kInvalidArgument,
                         "rig: argument 'data' must be aligned to %zu bytes", kArrayAlignment);
  }
  if (size < 8 || !fb::RigBufferHasIdentifier(data)) {
    return Status::error(StatusCode::kInvalidFile,
                         "rig: file identifier is not 'T2RG' (not a .t2mxrig file)");
  }
  flatbuffers::Verifier verifier(data, size, /*max_depth=*/16, /*max_tables=*/1u << 20);
  if (!fb::VerifyRigBuffer(verifier)) {
    return Status::error(StatusCode::kInvalidFile,
                         "rig: flatbuffers verification failed (truncated or corrupt buffer)");
  }
  const fb::Rig& file = *fb::GetRig(data);
  T2MX_RETURN_IF_ERROR(check_rig_invariants(file));
  if (file.file_size() != size) {
    return Status::error(StatusCode::kInvalidFile,
                         "rig field 'file_size': %llu recorded, but the file has %zu bytes "
                         "(truncated, or bytes appended)",
                         static_cast<unsigned long long>(file.file_size()), size);
  }
  Rig rig;
  T2MX_RETURN_IF_ERROR(rig.bind(data));
  return rig;
}

Status Rig::bind(const std::uint8_t* data) {
  file_ = fb::GetRig(data);
  num_vertices_ = file_->num_vertices();
  template_vertices_ = file_->template_vertices()->data();
  faces_ = data_or_null(file_->faces());
  num_faces_ = file_->faces() == nullptr ? 0 : file_->faces()->size() / 3;
  shape_ = view_of(file_->shape(), num_vertices_);
  expression_ = view_of(file_->expression(), num_vertices_);
  skin_weights_ = view_of(file_->skin_weights(), num_vertices_);
  joint_regressor_ = view_of(file_->joint_regressor(), motion::kNumJoints);

  num_correctives_ = 0;
  if (const fb::PoseCorrectives* correctives = file_->pose_correctives()) {
    correctives_fp16_ = correctives->value_type() == fb::ValueType::Float16;
    if (correctives->joints() != nullptr) {
      for (const fb::JointCorrective* joint : *correctives->joints()) {
        JointCorrectiveView& view = correctives_[num_correctives_++];
        view.joint = joint->joint();
        view.num_vertices = joint->vertices()->size();
        view.vertices = joint->vertices()->data();
        view.values_f32 = correctives_fp16_ ? nullptr : joint->values_f32()->data();
        view.values_f16 = correctives_fp16_ ? joint->values_f16()->data() : nullptr;
      }
    }
  }

  // J_regressor * template, in double (the regressor rows are long, up to the whole mesh).
  template_joints_ = allocate_floats(motion::kNumJoints * 3);
  if (template_joints_ == nullptr) {
    return Status::error(StatusCode::kOutOfMemory, "rig: no memory for the template joints");
  }
  for (int j = 0; j < motion::kNumJoints; ++j) {
    double sum[3] = {0.0, 0.0, 0.0};
    for (std::uint32_t n = joint_regressor_.row_offsets[j]; n < joint_regressor_.row_offsets[j + 1];
         ++n) {
      for (int c = 0; c < 3; ++c) {
        sum[c] += static_cast<double>(joint_regressor_.values[n]) *
                  template_vertices_[joint_regressor_.columns[n] * 3 + c];
      }
    }
    for (int c = 0; c < 3; ++c) template_joints_[j * 3 + c] = static_cast<float>(sum[c]);
  }
  T2MX_RETURN_IF_ERROR(
      regress_basis_checked(joint_regressor_, shape_, num_vertices_, "shape", &joint_shape_dirs_));
  T2MX_RETURN_IF_ERROR(regress_basis_checked(joint_regressor_, expression_, num_vertices_,
                                             "expression", &joint_expression_dirs_));
  return Status::success();
}

motion::Skeleton Rig::rest_skeleton() const {
  motion::Skeleton skeleton;
  std::memcpy(skeleton.rest_joints, template_joints_.get(), sizeof skeleton.rest_joints);
  return skeleton;
}

}  // namespace t2mx::rig
