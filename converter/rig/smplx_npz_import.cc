// SMPL-X npz -> RigSource (see smplx_npz_import.h): check every key's shape, widen/narrow to
// float32, then hand the dense arrays to runtime/rig/smplx_layout for the sparse layouts.
#include "converter/rig/smplx_npz_import.h"

#include <cmath>
#include <cstdio>
#include <set>

#include "runtime/motion/skeleton.h"
#include "runtime/rig/smplx_layout.h"

namespace t2mx::converter {
namespace {

constexpr std::int64_t kJoints = motion::kNumJoints;
constexpr std::int64_t kPoseFeatures = (kJoints - 1) * 9;  // 486

std::string shape_text(const std::vector<std::int64_t>& shape) {
  std::string text = "(";
  for (std::size_t i = 0; i < shape.size(); ++i) {
    if (i > 0) text += ", ";
    text += shape[i] < 0 ? std::string("*") : std::to_string(shape[i]);  // * = any size
  }
  return text + (shape.size() == 1 ? ",)" : ")");
}

Result<const exporter::NpyArray*> require(const exporter::NpzArchive& archive, const char* key) {
  const exporter::NpyArray* array = archive.find(key);
  if (array == nullptr) {
    return Status::error(StatusCode::kInvalidFile, "SMPL-X model: key '%s' is missing", key);
  }
  return array;
}

// `expected` entries of -1 match any size.
Status check_shape(const exporter::NpyArray& array, const char* key,
                   const std::vector<std::int64_t>& expected, const char* meaning) {
  bool matches = array.shape.size() == expected.size();
  for (std::size_t i = 0; matches && i < expected.size(); ++i) {
    matches = expected[i] < 0 || array.shape[i] == expected[i];
  }
  if (!matches) {
    return Status::error(StatusCode::kInvalidFile,
                         "SMPL-X model: key '%s' has shape %s, expected %s %s", key,
                         shape_text(array.shape).c_str(), shape_text(expected).c_str(), meaning);
  }
  return Status::success();
}

Result<std::vector<float>> floats_of(const exporter::NpyArray& array, const char* key) {
  if (array.dtype != exporter::DType::kFloat32 && array.dtype != exporter::DType::kFloat64) {
    return Status::error(StatusCode::kInvalidFile,
                         "SMPL-X model: key '%s' has dtype %s, expected float32 or float64", key,
                         exporter::dtype_name(array.dtype));
  }
  Result<std::vector<float>> values = array.to_float32();
  if (!values.ok()) return values.status().with_context("SMPL-X model: key '%s'", key);
  for (std::size_t i = 0; i < values->size(); ++i) {
    if (!std::isfinite((*values)[i])) {
      return Status::error(StatusCode::kInvalidFile,
                           "SMPL-X model: key '%s' element %zu is not finite (in float32)", key, i);
    }
  }
  return values;
}

}  // namespace

std::vector<std::string> smplx_model_keys() {
  return {"v_template", "shapedirs", "posedirs", "J_regressor", "weights", "kintree_table", "f"};
}

Result<rig::RigSource> import_smplx_npz(const exporter::NpzArchive& archive,
                                        const SmplxImportOptions& options,
                                        std::vector<std::string>* notes) {
  T2MX_ASSIGN_OR_RETURN(const exporter::NpyArray* v_template, require(archive, "v_template"));
  T2MX_ASSIGN_OR_RETURN(const exporter::NpyArray* shapedirs, require(archive, "shapedirs"));
  T2MX_ASSIGN_OR_RETURN(const exporter::NpyArray* posedirs, require(archive, "posedirs"));
  T2MX_ASSIGN_OR_RETURN(const exporter::NpyArray* regressor, require(archive, "J_regressor"));
  T2MX_ASSIGN_OR_RETURN(const exporter::NpyArray* weights, require(archive, "weights"));
  T2MX_ASSIGN_OR_RETURN(const exporter::NpyArray* kintree, require(archive, "kintree_table"));
  T2MX_ASSIGN_OR_RETURN(const exporter::NpyArray* faces, require(archive, "f"));

  T2MX_RETURN_IF_ERROR(check_shape(*v_template, "v_template", {-1, 3}, "(V, 3)"));
  const std::int64_t V = v_template->shape[0];
  if (V <= 0 || V > (std::int64_t{1} << 24)) {
    return Status::error(StatusCode::kInvalidFile,
                         "SMPL-X model: key 'v_template' has %lld vertices",
                         static_cast<long long>(V));
  }
  T2MX_RETURN_IF_ERROR(
      check_shape(*shapedirs, "shapedirs", {V, 3, -1}, "(V, 3, 400: 300 shape + 100 expression)"));
  const std::int64_t total_components = shapedirs->shape[2];
  std::int64_t file_betas = 0;
  if (total_components == 400) {
    file_betas = 300;
  } else if (total_components == 20) {
    file_betas = 10;  // SMPL-X v1.0: 10 shape + 10 expression
  } else {
    return Status::error(StatusCode::kInvalidFile,
                         "SMPL-X model: key 'shapedirs' has %lld components, expected 400 (300 "
                         "shape + 100 expression) or 20 (SMPL-X v1.0: 10 + 10)",
                         static_cast<long long>(total_components));
  }
  const std::int64_t file_expression = total_components - file_betas;
  T2MX_RETURN_IF_ERROR(check_shape(*posedirs, "posedirs", {V, 3, kPoseFeatures}, "(V, 3, 486)"));
  T2MX_RETURN_IF_ERROR(check_shape(*regressor, "J_regressor", {kJoints, V}, "(55, V)"));
  T2MX_RETURN_IF_ERROR(check_shape(*weights, "weights", {V, kJoints}, "(V, 55)"));
  T2MX_RETURN_IF_ERROR(check_shape(*kintree, "kintree_table", {2, kJoints}, "(2, 55)"));
  T2MX_RETURN_IF_ERROR(check_shape(*faces, "f", {-1, 3}, "(F, 3)"));

  // The kinematic tree must be SMPL-X's (the runtime's forward kinematics assumes it).
  Result<std::vector<std::int64_t>> tree = kintree->to_int64();
  if (!tree.ok()) return tree.status().with_context("SMPL-X model: key 'kintree_table'");
  for (std::int64_t j = 0; j < kJoints; ++j) {
    const std::int64_t parent = (*tree)[j];
    const std::int64_t child = (*tree)[kJoints + j];
    const bool root_ok = j == 0 && (parent < 0 || parent >= kJoints);
    if (child != j || (j > 0 && parent != motion::kSmplxParents[j]) || (j == 0 && !root_ok)) {
      return Status::error(StatusCode::kInvalidFile,
                           "SMPL-X model: key 'kintree_table' column %lld is (%lld, %lld), "
                           "SMPL-X's is (%d, %lld)",
                           static_cast<long long>(j), static_cast<long long>(parent),
                           static_cast<long long>(child), motion::kSmplxParents[j],
                           static_cast<long long>(j));
    }
  }
  Result<std::vector<std::int64_t>> face_indices = faces->to_int64();
  if (!face_indices.ok()) return face_indices.status().with_context("SMPL-X model: key 'f'");

  T2MX_ASSIGN_OR_RETURN(std::vector<float> template_values, floats_of(*v_template, "v_template"));
  T2MX_ASSIGN_OR_RETURN(std::vector<float> shape_values, floats_of(*shapedirs, "shapedirs"));
  T2MX_ASSIGN_OR_RETURN(std::vector<float> pose_values, floats_of(*posedirs, "posedirs"));
  T2MX_ASSIGN_OR_RETURN(std::vector<float> regressor_values, floats_of(*regressor, "J_regressor"));
  T2MX_ASSIGN_OR_RETURN(std::vector<float> weight_values, floats_of(*weights, "weights"));

  const auto num_vertices = static_cast<std::uint32_t>(V);
  rig::RigSource source;
  source.name = "smplx";
  source.provenance = "converted by t2mx-convert rig from " + options.source_name +
                      " (SMPL-X model, licensed: https://smpl-x.is.tue.mpg.de; do not "
                      "redistribute)";
  source.num_vertices = num_vertices;
  source.template_vertices = std::move(template_values);
  source.joint_names.assign(motion::kSmplxJointNames, motion::kSmplxJointNames + kJoints);
  const auto betas =
      static_cast<std::uint32_t>(std::min<std::int64_t>(file_betas, options.max_betas));
  const auto expression =
      static_cast<std::uint32_t>(std::min<std::int64_t>(file_expression, options.max_expression));
  source.shape = rig::blend_shapes_from_smplx(
      shape_values.data(), num_vertices, static_cast<std::uint32_t>(total_components), 0, betas);
  source.expression = rig::blend_shapes_from_smplx(
      shape_values.data(), num_vertices, static_cast<std::uint32_t>(total_components),
      static_cast<std::uint32_t>(file_betas), expression);
  source.joint_regressor =
      rig::sparse_rows_from_dense(regressor_values.data(), kJoints, num_vertices);
  source.skin_weights = rig::sparse_rows_from_dense(weight_values.data(), num_vertices, kJoints);
  source.correctives = rig::correctives_from_posedirs(pose_values.data(), num_vertices,
                                                      options.posedirs_drop_threshold);
  source.correctives_fp16 = options.posedirs_fp16;
  source.corrective_drop_threshold = options.posedirs_drop_threshold;
  source.faces.reserve(face_indices->size());
  for (std::size_t i = 0; i < face_indices->size(); ++i) {
    const std::int64_t index = (*face_indices)[i];
    if (index < 0 || index >= V) {
      return Status::error(StatusCode::kInvalidFile,
                           "SMPL-X model: key 'f' element %zu is %lld, outside 0..%lld", i,
                           static_cast<long long>(index), static_cast<long long>(V - 1));
    }
    source.faces.push_back(static_cast<std::uint32_t>(index));
  }

  if (notes != nullptr) {
    const std::vector<std::string> keys = smplx_model_keys();
    const std::set<std::string> used(keys.begin(), keys.end());
    for (const exporter::NpzEntry& entry : archive.entries) {
      if (used.count(entry.name) == 0)
        notes->push_back(entry.name + ": not used by the rig; skipped");
    }
    for (const std::string& key : archive.not_read)
      notes->push_back(key + ": not used by the rig; skipped");
    for (const std::string& line : archive.skipped) notes->push_back(line);
  }
  return Result<rig::RigSource>(std::move(source));
}

}  // namespace t2mx::converter
