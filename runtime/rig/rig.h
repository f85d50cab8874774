// Rig: a verified, read-only view of a .t2mxrig file (schemas/t2mx_rig.fbs), plus what is
// precomputed once at load so a frame never touches the full joint regressor: the joint rest
// positions of the template and the joint offsets of every shape and expression component
// (J is linear in [betas; expression], so J = J_template + J_dirs * coefficients).
//
// Ownership: a Rig made by open() owns its file mapping; one made by from_bytes() borrows the
// bytes, which must stay valid and unchanged for the Rig's lifetime. Either way the Rig owns
// the precomputed joint arrays (allocated once at load). All views it hands out live as long
// as the Rig. A Rig is immutable after load, so any number of RigDrivers (one per session or
// thread) may share it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>

#include "platform/file_mapping.h"
#include "runtime/core/result.h"
#include "runtime/motion/skeleton.h"

namespace t2mx::schema::rig {
struct Rig;
}

namespace t2mx::rig {

// The schema version this runtime reads and the converter writes (2: file_size required).
constexpr std::uint32_t kRigSchemaVersion = 2;
// Nine entries of a 3x3 rotation per pose-corrective joint (SMPL-X's pose_feature).
constexpr int kCorrectiveFeaturesPerJoint = 9;
// Offsets c*9+e for 3 coordinates x 9 rotation entries.
constexpr int kCorrectiveValuesPerVertex = 27;
// Vertices per block of stored corrective values (schemas/t2mx_rig.fbs).
constexpr std::uint32_t kCorrectiveBlock = 16;
// Floats (or halves) a joint corrective over `support` vertices stores.
constexpr std::size_t corrective_value_count(std::uint32_t support) {
  return std::size_t{(support + kCorrectiveBlock - 1) / kCorrectiveBlock} *
         kCorrectiveValuesPerVertex * kCorrectiveBlock;
}
// Tolerances the loader applies (documented in the schema).
constexpr float kSkinWeightSumTolerance = 1e-4f;
// Loose on purpose: the check catches garbage (a scaled or empty row), not a model whose regressor
// rows sum to 0.99; the forward pass uses whatever the rows are.
constexpr float kRegressorSumTolerance = 5e-2f;
// Alignment of every big array inside the file.
constexpr std::size_t kArrayAlignment = 64;

// One blend-shape basis (shape or expression). `vertices` is null when the support is every
// vertex in order (then support_size == num_vertices of the rig).
struct BlendShapeView {
  std::uint32_t num_components = 0;
  std::uint32_t support_size = 0;
  const std::uint32_t* vertices = nullptr;
  // (num_components, support_size, 3), metres per unit coefficient.
  const float* deltas = nullptr;
};

// A CSR matrix (see SparseRows in the schema).
struct SparseRowsView {
  std::uint32_t rows = 0;
  const std::uint32_t* row_offsets = nullptr;  // rows + 1
  const std::uint32_t* columns = nullptr;
  const float* values = nullptr;
};

// The pose correctives of one joint. Exactly one of values_f32 / values_f16 is set; values are
// blocked by kCorrectiveBlock vertices: value[c][e][i] at ((i / 16) * 27 + c * 9 + e) * 16 + i % 16
// (zero past num_vertices in the last block).
struct JointCorrectiveView {
  int joint = 0;
  std::uint32_t num_vertices = 0;
  const std::uint32_t* vertices = nullptr;
  const float* values_f32 = nullptr;
  const std::uint16_t* values_f16 = nullptr;
};

class Rig {
 public:
  // Maps and loads `path`. Errors: those of MappedFile::open, and those of from_bytes with the
  // path as context.
  static Result<Rig> open(const char* path);
  // Verifies and views `size` bytes at `data` (borrowed; must be 64-byte aligned, as a mapping
  // is, and outlive the Rig). Errors: kInvalidFile naming the field that breaks an invariant
  // of the schema, kUnsupportedVersion for another schema_version, kOutOfMemory if the
  // precomputed joint arrays cannot be allocated.
  static Result<Rig> from_bytes(const std::uint8_t* data, std::size_t size);

  Rig(Rig&&) noexcept = default;
  Rig& operator=(Rig&&) noexcept = default;
  Rig(const Rig&) = delete;
  Rig& operator=(const Rig&) = delete;
  ~Rig() = default;

  const schema::rig::Rig& file() const { return *file_; }
  std::uint32_t num_vertices() const { return num_vertices_; }
  std::uint32_t num_faces() const { return num_faces_; }
  // (num_vertices, 3) rest mesh, metres.
  const float* template_vertices() const { return template_vertices_; }
  // (num_faces, 3) triangle vertex indices, or null when the file has none.
  const std::uint32_t* faces() const { return faces_; }
  const BlendShapeView& shape() const { return shape_; }
  const BlendShapeView& expression() const { return expression_; }
  const SparseRowsView& skin_weights() const { return skin_weights_; }
  const SparseRowsView& joint_regressor() const { return joint_regressor_; }
  int num_joint_correctives() const { return num_correctives_; }
  const JointCorrectiveView& joint_corrective(int index) const { return correctives_[index]; }
  bool correctives_are_fp16() const { return correctives_fp16_; }

  // (55, 3) joint rest positions of the template (J_regressor * template), metres.
  const float* template_joints() const { return template_joints_.get(); }
  // (shape().num_components, 55, 3) and (expression().num_components, 55, 3): the joint offsets
  // of one unit of each component (J_regressor * deltas).
  const float* joint_shape_dirs() const { return joint_shape_dirs_.get(); }
  const float* joint_expression_dirs() const { return joint_expression_dirs_.get(); }
  // The rest skeleton with zero shape and expression (the canonical skeleton of ARCHITECTURE.md).
  motion::Skeleton rest_skeleton() const;

 private:
  Rig() = default;
  // Reads the views out of a verified buffer and precomputes the joint arrays.
  Status bind(const std::uint8_t* data);

  std::optional<platform::MappedFile> mapping_;
  const schema::rig::Rig* file_ = nullptr;
  std::uint32_t num_vertices_ = 0;
  std::uint32_t num_faces_ = 0;
  const float* template_vertices_ = nullptr;
  const std::uint32_t* faces_ = nullptr;
  BlendShapeView shape_;
  BlendShapeView expression_;
  SparseRowsView skin_weights_;
  SparseRowsView joint_regressor_;
  JointCorrectiveView correctives_[motion::kNumJoints - 1];
  int num_correctives_ = 0;
  bool correctives_fp16_ = false;
  std::unique_ptr<float[]> template_joints_;
  std::unique_ptr<float[]> joint_shape_dirs_;
  std::unique_ptr<float[]> joint_expression_dirs_;
};

// Checks every invariant of the schema on a buffer that already passed the flatbuffers
// Verifier. Returns kInvalidFile naming the first field at fault. Exposed for tests and for
// the converter's self-check.
Status check_rig_invariants(const schema::rig::Rig& rig);

}  // namespace t2mx::rig
