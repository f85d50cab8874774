// Serialising a RigSource into a .t2mxrig flatbuffer (see rig_builder.h).
#include "runtime/rig/rig_builder.h"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>

#include "platform/atomic_file.h"
#include "runtime/core/half.h"
#include "runtime/rig/rig.h"
#include "schemas/t2mx_rig_generated.h"

namespace t2mx::rig {
namespace {

namespace fb = ::t2mx::schema::rig;

template <typename T>
flatbuffers::Offset<flatbuffers::Vector<T>> aligned_vector(flatbuffers::FlatBufferBuilder& builder,
                                                           const std::vector<T>& values) {
  builder.ForceVectorAlignment(values.size(), sizeof(T), kArrayAlignment);
  return builder.CreateVector(values);
}

flatbuffers::Offset<fb::SparseRows> build_sparse(flatbuffers::FlatBufferBuilder& builder,
                                                 const SparseRowsSource& source) {
  const auto offsets = builder.CreateVector(source.row_offsets);
  const auto columns = builder.CreateVector(source.columns);
  const auto values = builder.CreateVector(source.values);
  return fb::CreateSparseRows(builder, offsets, columns, values);
}

flatbuffers::Offset<fb::BlendShapes> build_blend_shapes(flatbuffers::FlatBufferBuilder& builder,
                                                        const BlendShapesSource& source) {
  if (source.num_components == 0) return 0;
  const auto names = builder.CreateVectorOfStrings(source.component_names);
  const auto vertices = builder.CreateVector(source.vertices);
  const auto deltas = aligned_vector(builder, source.deltas);
  return fb::CreateBlendShapes(builder, source.num_components, names, vertices, deltas);
}

// Planar (3, 9, S) values -> the file's blocks of 16 vertices (zero-padded). A source whose
// value count is not 27 * S is passed through as it is, so the loader reports it.
std::vector<float> blocked_corrective_values(const JointCorrectiveSource& joint) {
  const std::size_t support = joint.vertices.size();
  if (joint.values.size() != support * kCorrectiveValuesPerVertex) return joint.values;
  std::vector<float> blocked(corrective_value_count(static_cast<std::uint32_t>(support)), 0.0f);
  for (int ce = 0; ce < kCorrectiveValuesPerVertex; ++ce) {
    for (std::size_t i = 0; i < support; ++i) {
      blocked[((i / kCorrectiveBlock) * kCorrectiveValuesPerVertex + ce) * kCorrectiveBlock +
              i % kCorrectiveBlock] = joint.values[ce * support + i];
    }
  }
  return blocked;
}

flatbuffers::Offset<fb::PoseCorrectives> build_correctives(flatbuffers::FlatBufferBuilder& builder,
                                                           const RigSource& source) {
  if (source.correctives.empty()) return 0;
  std::vector<flatbuffers::Offset<fb::JointCorrective>> joints;
  for (const JointCorrectiveSource& joint : source.correctives) {
    const auto vertices = builder.CreateVector(joint.vertices);
    const std::vector<float> blocked = blocked_corrective_values(joint);
    flatbuffers::Offset<flatbuffers::Vector<float>> f32 = 0;
    flatbuffers::Offset<flatbuffers::Vector<std::uint16_t>> f16 = 0;
    if (source.correctives_fp16) {
      std::vector<std::uint16_t> halves(blocked.size());
      for (std::size_t i = 0; i < halves.size(); ++i) halves[i] = float_to_half(blocked[i]);
      f16 = aligned_vector(builder, halves);
    } else {
      f32 = aligned_vector(builder, blocked);
    }
    joints.push_back(fb::CreateJointCorrective(builder, static_cast<std::uint8_t>(joint.joint),
                                               vertices, f32, f16));
  }
  const auto joint_vector = builder.CreateVector(joints);
  return fb::CreatePoseCorrectives(
      builder, source.correctives_fp16 ? fb::ValueType::Float16 : fb::ValueType::Float32,
      source.corrective_drop_threshold, joint_vector);
}

}  // namespace

std::vector<std::uint8_t> build_rig_file(const RigSource& source) {
  flatbuffers::FlatBufferBuilder builder(1 << 20);
  const auto name = builder.CreateString(source.name);
  const auto provenance = builder.CreateString(source.provenance);
  std::vector<std::int8_t> parents(motion::kSmplxParents,
                                   motion::kSmplxParents + motion::kNumJoints);
  const auto parent_vector = builder.CreateVector(parents);
  const auto joint_names = builder.CreateVectorOfStrings(source.joint_names);
  const auto template_vertices = aligned_vector(builder, source.template_vertices);
  const auto shape = build_blend_shapes(builder, source.shape);
  const auto expression = build_blend_shapes(builder, source.expression);
  const auto regressor = build_sparse(builder, source.joint_regressor);
  const auto weights = build_sparse(builder, source.skin_weights);
  const auto correctives = build_correctives(builder, source);
  const auto faces = builder.CreateVector(source.faces);
  // file_size starts as a placeholder that is not the default (so the field is written) and
  // is patched to the real size once the buffer is complete.
  const auto rig =
      fb::CreateRig(builder, kRigSchemaVersion, name, provenance, source.num_vertices,
                    parent_vector, joint_names, template_vertices, shape, expression, regressor,
                    weights, correctives, faces, std::numeric_limits<std::uint64_t>::max());
  fb::FinishRigBuffer(builder, rig);
  std::vector<std::uint8_t> bytes(builder.GetBufferPointer(),
                                  builder.GetBufferPointer() + builder.GetSize());
  flatbuffers::GetMutableRoot<flatbuffers::Table>(bytes.data())
      ->SetField<std::uint64_t>(fb::Rig::VT_FILE_SIZE, bytes.size(), 0);
  return bytes;
}

Status verify_rig_bytes(const std::vector<std::uint8_t>& bytes) {
  if (bytes.empty()) return Status::error(StatusCode::kInvalidFile, "rig: empty buffer");
  const std::size_t padded =
      (bytes.size() + kArrayAlignment - 1) / kArrayAlignment * kArrayAlignment;
  std::unique_ptr<std::uint8_t, decltype(&std::free)> copy(
      static_cast<std::uint8_t*>(std::aligned_alloc(kArrayAlignment, padded)), &std::free);
  if (copy == nullptr) return Status::error(StatusCode::kOutOfMemory, "rig: no memory to verify");
  std::memcpy(copy.get(), bytes.data(), bytes.size());
  Result<Rig> rig = Rig::from_bytes(copy.get(), bytes.size());
  return rig.ok() ? Status::success() : rig.status();
}

Status write_rig_file(const RigSource& source, const char* path) {
  const std::vector<std::uint8_t> bytes = build_rig_file(source);
  T2MX_RETURN_IF_ERROR(verify_rig_bytes(bytes));
  // Never in place: a process that has the old rig mapped would die of SIGBUS.
  return platform::write_file_atomically(path, bytes.data(), bytes.size());
}

}  // namespace t2mx::rig
