// The semantic check of a .t2mxrig: every invariant schemas/t2mx_rig.fbs states, checked after
// the flatbuffers Verifier (which only proves the offsets are in bounds). Each failure names the
// field, so a bad file is diagnosed from the message alone.
#include <cmath>
#include <cstdint>
#include <cstdio>

#include "runtime/motion/skeleton.h"
#include "runtime/rig/rig.h"
#include "schemas/t2mx_rig_generated.h"

namespace t2mx::rig {
namespace {

namespace fb = ::t2mx::schema::rig;

Status invalid(const char* field, const char* what) {
  return Status::error(StatusCode::kInvalidFile, "rig field '%s': %s", field, what);
}

bool is_aligned(const void* pointer) {
  return reinterpret_cast<std::uintptr_t>(pointer) % kArrayAlignment == 0;
}

template <typename T>
Status check_aligned(const flatbuffers::Vector<T>* vector, const char* field) {
  if (vector != nullptr && vector->size() > 0 && !is_aligned(vector->data())) {
    return Status::error(StatusCode::kInvalidFile, "rig field '%s': data not aligned to %zu bytes",
                         field, kArrayAlignment);
  }
  return Status::success();
}

Status check_finite(const flatbuffers::Vector<float>* vector, const char* field) {
  if (vector == nullptr) return Status::success();
  for (flatbuffers::uoffset_t i = 0; i < vector->size(); ++i) {
    if (!std::isfinite(vector->Get(i))) {
      return Status::error(StatusCode::kInvalidFile, "rig field '%s': element %u is not finite",
                           field, i);
    }
  }
  return Status::success();
}

Status check_increasing_indices(const flatbuffers::Vector<std::uint32_t>* indices,
                                std::uint32_t limit, const char* field) {
  if (indices == nullptr) return Status::success();
  for (flatbuffers::uoffset_t i = 0; i < indices->size(); ++i) {
    const std::uint32_t index = indices->Get(i);
    if (index >= limit) {
      return Status::error(StatusCode::kInvalidFile,
                           "rig field '%s': index %u at %u is out of range (limit %u)", field,
                           index, i, limit);
    }
    if (i > 0 && index <= indices->Get(i - 1)) {
      return Status::error(StatusCode::kInvalidFile,
                           "rig field '%s': indices not strictly increasing at %u", field, i);
    }
  }
  return Status::success();
}

// A CSR matrix of `rows` x `columns`; each row's values must sum to 1 within `sum_tolerance`,
// and, when `unit_interval`, each value must lie in [0, 1].
Status check_sparse_rows(const fb::SparseRows* matrix, std::uint32_t rows, std::uint32_t columns,
                         float sum_tolerance, bool unit_interval, const char* field) {
  char name[96];
  if (matrix == nullptr) return invalid(field, "missing");
  const auto* offsets = matrix->row_offsets();
  const auto* cols = matrix->columns();
  const auto* values = matrix->values();
  std::snprintf(name, sizeof name, "%s.row_offsets", field);
  if (offsets == nullptr || offsets->size() != rows + 1) {
    return Status::error(StatusCode::kInvalidFile, "rig field '%s': expected %u entries, got %u",
                         name, rows + 1, offsets == nullptr ? 0u : offsets->size());
  }
  const std::uint32_t nnz = cols == nullptr ? 0 : cols->size();
  if ((values == nullptr ? 0u : values->size()) != nnz) {
    std::snprintf(name, sizeof name, "%s.values", field);
    return invalid(name, "length differs from columns");
  }
  if (offsets->Get(0) != 0 || offsets->Get(rows) != nnz) {
    return invalid(name, "must start at 0 and end at the number of entries");
  }
  for (std::uint32_t r = 0; r < rows; ++r) {
    const std::uint32_t begin = offsets->Get(r);
    const std::uint32_t end = offsets->Get(r + 1);
    if (end < begin || end > nnz) {
      return Status::error(StatusCode::kInvalidFile, "rig field '%s': decreasing at row %u", name,
                           r);
    }
    if (unit_interval && begin == end) {
      return Status::error(StatusCode::kInvalidFile, "rig field '%s': row %u is empty", field, r);
    }
    double sum = 0.0;
    for (std::uint32_t k = begin; k < end; ++k) {
      const std::uint32_t column = cols->Get(k);
      if (column >= columns || (k > begin && column <= cols->Get(k - 1))) {
        return Status::error(StatusCode::kInvalidFile,
                             "rig field '%s.columns': row %u has column %u out of range or order",
                             field, r, column);
      }
      const float value = values->Get(k);
      if (!std::isfinite(value) || (unit_interval && (value < 0.0f || value > 1.0f))) {
        return Status::error(StatusCode::kInvalidFile,
                             "rig field '%s.values': row %u has value %g out of range", field, r,
                             static_cast<double>(value));
      }
      sum += value;
    }
    if (std::fabs(sum - 1.0) > sum_tolerance) {
      return Status::error(StatusCode::kInvalidFile,
                           "rig field '%s': row %u sums to %.6f, not 1 (tolerance %g)", field, r,
                           sum, static_cast<double>(sum_tolerance));
    }
  }
  return Status::success();
}

Status check_blend_shapes(const fb::BlendShapes* basis, std::uint32_t num_vertices,
                          const char* field) {
  if (basis == nullptr) return Status::success();
  char name[96];
  const std::uint32_t k = basis->num_components();
  if (basis->component_names() != nullptr && basis->component_names()->size() != 0 &&
      basis->component_names()->size() != k) {
    std::snprintf(name, sizeof name, "%s.component_names", field);
    return invalid(name, "must be empty or hold num_components names");
  }
  std::snprintf(name, sizeof name, "%s.vertices", field);
  T2MX_RETURN_IF_ERROR(check_increasing_indices(basis->vertices(), num_vertices, name));
  const std::uint64_t support = (basis->vertices() == nullptr || basis->vertices()->size() == 0)
                                    ? num_vertices
                                    : basis->vertices()->size();
  std::snprintf(name, sizeof name, "%s.deltas", field);
  const std::uint64_t expected = static_cast<std::uint64_t>(k) * support * 3;
  const std::uint64_t got = basis->deltas() == nullptr ? 0 : basis->deltas()->size();
  if (got != expected) {
    return Status::error(StatusCode::kInvalidFile,
                         "rig field '%s': expected %llu floats (%u components x %llu vertices x "
                         "3), got %llu",
                         name, static_cast<unsigned long long>(expected), k,
                         static_cast<unsigned long long>(support),
                         static_cast<unsigned long long>(got));
  }
  T2MX_RETURN_IF_ERROR(check_aligned(basis->deltas(), name));
  return check_finite(basis->deltas(), name);
}

Status check_pose_correctives(const fb::PoseCorrectives* correctives, std::uint32_t num_vertices) {
  if (correctives == nullptr) return Status::success();
  const bool fp16 = correctives->value_type() == fb::ValueType::Float16;
  if (correctives->value_type() != fb::ValueType::Float32 && !fp16) {
    return invalid("pose_correctives.value_type", "unknown value type");
  }
  if (!std::isfinite(correctives->drop_threshold()) || correctives->drop_threshold() < 0.0f) {
    return invalid("pose_correctives.drop_threshold", "must be finite and >= 0");
  }
  const auto* joints = correctives->joints();
  if (joints == nullptr) return Status::success();
  int previous_joint = 0;
  for (flatbuffers::uoffset_t n = 0; n < joints->size(); ++n) {
    const fb::JointCorrective* joint = joints->Get(n);
    char name[96];
    std::snprintf(name, sizeof name, "pose_correctives.joints[%u].joint", n);
    if (joint->joint() < 1 || joint->joint() >= motion::kNumJoints ||
        joint->joint() <= previous_joint) {
      return invalid(name, "must be in 1..54 and strictly increasing");
    }
    previous_joint = joint->joint();
    std::snprintf(name, sizeof name, "pose_correctives.joints[%u].vertices", n);
    if (joint->vertices() == nullptr || joint->vertices()->size() == 0) {
      return invalid(name, "must not be empty");
    }
    T2MX_RETURN_IF_ERROR(check_increasing_indices(joint->vertices(), num_vertices, name));
    const std::uint64_t expected = corrective_value_count(joint->vertices()->size());
    const auto* f32 = joint->values_f32();
    const auto* f16 = joint->values_f16();
    const std::uint64_t got32 = f32 == nullptr ? 0 : f32->size();
    const std::uint64_t got16 = f16 == nullptr ? 0 : f16->size();
    std::snprintf(name, sizeof name, "pose_correctives.joints[%u].%s", n,
                  fp16 ? "values_f16" : "values_f32");
    if ((fp16 ? got16 : got32) != expected || (fp16 ? got32 : got16) != 0) {
      return Status::error(
          StatusCode::kInvalidFile,
          "rig field '%s': expected %llu values (27 per vertex, blocks of 16), and none in "
          "the other value type",
          name, static_cast<unsigned long long>(expected));
    }
    if (fp16) {
      T2MX_RETURN_IF_ERROR(check_aligned(f16, name));
      for (flatbuffers::uoffset_t i = 0; i < f16->size(); ++i) {
        if ((f16->Get(i) & 0x7C00u) == 0x7C00u) {
          return Status::error(StatusCode::kInvalidFile, "rig field '%s': element %u is not finite",
                               name, i);
        }
      }
    } else {
      T2MX_RETURN_IF_ERROR(check_aligned(f32, name));
      T2MX_RETURN_IF_ERROR(check_finite(f32, name));
    }
  }
  return Status::success();
}

}  // namespace

Status check_rig_invariants(const fb::Rig& rig) {
  if (rig.schema_version() != kRigSchemaVersion) {
    return Status::error(StatusCode::kUnsupportedVersion,
                         "rig field 'schema_version': %u, this runtime reads %u (convert the rig "
                         "again with t2mx-convert rig or standin-rig)",
                         rig.schema_version(), kRigSchemaVersion);
  }
  const std::uint32_t num_vertices = rig.num_vertices();
  if (num_vertices == 0) return invalid("num_vertices", "must be > 0");

  const auto* parents = rig.joint_parents();
  if (parents == nullptr || parents->size() != motion::kNumJoints) {
    return invalid("joint_parents", "must hold 55 entries");
  }
  for (int j = 0; j < motion::kNumJoints; ++j) {
    const int parent = parents->Get(j);
    if (j == 0 ? parent != -1 : (parent < 0 || parent >= j)) {
      return Status::error(StatusCode::kInvalidFile,
                           "rig field 'joint_parents': joint %d has parent %d (parents must "
                           "precede children, root -1)",
                           j, parent);
    }
    if (parent != motion::kSmplxParents[j]) {
      return Status::error(StatusCode::kInvalidFile,
                           "rig field 'joint_parents': joint %d has parent %d, SMPL-X's is %d", j,
                           parent, motion::kSmplxParents[j]);
    }
  }
  if (rig.joint_names() != nullptr && rig.joint_names()->size() != 0 &&
      rig.joint_names()->size() != motion::kNumJoints) {
    return invalid("joint_names", "must be empty or hold 55 names");
  }

  const auto* vertices = rig.template_vertices();
  if (vertices == nullptr || vertices->size() != static_cast<std::uint64_t>(num_vertices) * 3) {
    return Status::error(StatusCode::kInvalidFile,
                         "rig field 'template_vertices': expected %llu floats (num_vertices x 3)",
                         static_cast<unsigned long long>(num_vertices) * 3);
  }
  T2MX_RETURN_IF_ERROR(check_aligned(vertices, "template_vertices"));
  T2MX_RETURN_IF_ERROR(check_finite(vertices, "template_vertices"));

  T2MX_RETURN_IF_ERROR(check_blend_shapes(rig.shape(), num_vertices, "shape"));
  T2MX_RETURN_IF_ERROR(check_blend_shapes(rig.expression(), num_vertices, "expression"));
  T2MX_RETURN_IF_ERROR(check_sparse_rows(rig.joint_regressor(), motion::kNumJoints, num_vertices,
                                         kRegressorSumTolerance, false, "joint_regressor"));
  T2MX_RETURN_IF_ERROR(check_sparse_rows(rig.skin_weights(), num_vertices, motion::kNumJoints,
                                         kSkinWeightSumTolerance, true, "skin_weights"));
  T2MX_RETURN_IF_ERROR(check_pose_correctives(rig.pose_correctives(), num_vertices));

  if (const auto* faces = rig.faces()) {
    if (faces->size() % 3 != 0) return invalid("faces", "length is not a multiple of 3");
    for (flatbuffers::uoffset_t i = 0; i < faces->size(); ++i) {
      if (faces->Get(i) >= num_vertices) {
        return Status::error(StatusCode::kInvalidFile,
                             "rig field 'faces': index %u at %u is out of range (limit %u)",
                             faces->Get(i), i, num_vertices);
      }
    }
  }
  return Status::success();
}

}  // namespace t2mx::rig
