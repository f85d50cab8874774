// Typed npz access for the readers (see npz_fields.h).
#include "training/data/readers/npz_fields.h"

#include <cmath>

#include "runtime/export/smplx_motion_files.h"
#include "runtime/motion/motion_limits.h"

namespace t2mx::data {
namespace {

Result<const exporter::NpyArray*> find_key(const exporter::NpzArchive& archive,
                                           const std::string& file, const std::string& name) {
  const exporter::NpyArray* array = archive.find(name);
  if (array == nullptr) {
    if (const std::string* reason = archive.skip_reason(name)) {
      return Status::error(StatusCode::kInvalidFile, "%s: key '%s' was not read: %s", file.c_str(),
                           name.c_str(), reason->c_str());
    }
    return Status::error(StatusCode::kInvalidFile, "%s: key '%s' is missing", file.c_str(),
                         name.c_str());
  }
  return array;
}

Result<std::vector<float>> finite_floats(const exporter::NpyArray& array, const std::string& file,
                                         const std::string& name) {
  Result<std::vector<float>> values = array.to_float32();
  if (!values.ok()) return values.status().with_context("%s: key '%s'", file.c_str(), name.c_str());
  const std::vector<float>& v = values.value();
  for (size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) {
      return Status::error(StatusCode::kInvalidFile, "%s: key '%s' element %zu is not finite",
                           file.c_str(), name.c_str(), i);
    }
  }
  return std::move(values).value();
}

}  // namespace

Result<std::vector<float>> npz_matrix(const exporter::NpzArchive& archive, const std::string& file,
                                      const std::string& name, int width, int* rows,
                                      int* width_out) {
  T2MX_ASSIGN_OR_RETURN(const exporter::NpyArray* array, find_key(archive, file, name));
  if (array->shape.size() != 2 || (width > 0 && array->shape[1] != width)) {
    if (width > 0) {
      return Status::error(StatusCode::kInvalidFile, "%s: key '%s' must have shape (T, %d)",
                           file.c_str(), name.c_str(), width);
    }
    return Status::error(StatusCode::kInvalidFile, "%s: key '%s' must be 2-d", file.c_str(),
                         name.c_str());
  }
  if (array->shape[0] > motion::kMaxFrames) {
    return Status::error(StatusCode::kInvalidFile,
                         "%s: key '%s' has %lld rows, more than the %d frames a motion may have",
                         file.c_str(), name.c_str(), static_cast<long long>(array->shape[0]),
                         motion::kMaxFrames);
  }
  *rows = static_cast<int>(array->shape[0]);
  if (width_out != nullptr) *width_out = static_cast<int>(array->shape[1]);
  return finite_floats(*array, file, name);
}

Result<std::vector<float>> npz_vector(const exporter::NpzArchive& archive, const std::string& file,
                                      const std::string& name) {
  T2MX_ASSIGN_OR_RETURN(const exporter::NpyArray* array, find_key(archive, file, name));
  if (array->shape.size() > 1) {
    return Status::error(StatusCode::kInvalidFile, "%s: key '%s' must be 1-d", file.c_str(),
                         name.c_str());
  }
  return finite_floats(*array, file, name);
}

Result<double> npz_scalar(const exporter::NpzArchive& archive, const std::string& file,
                          const std::string& name) {
  T2MX_ASSIGN_OR_RETURN(const exporter::NpyArray* array, find_key(archive, file, name));
  if (array->element_count() != 1) {
    return Status::error(StatusCode::kInvalidFile, "%s: key '%s' must be a scalar", file.c_str(),
                         name.c_str());
  }
  Result<std::vector<double>> values = array->to_float64();
  if (!values.ok()) return values.status().with_context("%s: key '%s'", file.c_str(), name.c_str());
  return values.value()[0];
}

Result<std::string> npz_string(const exporter::NpzArchive& archive, const std::string& file,
                               const std::string& name) {
  T2MX_ASSIGN_OR_RETURN(const exporter::NpyArray* array, find_key(archive, file, name));
  if (array->element_count() != 1) {
    return Status::error(StatusCode::kInvalidFile, "%s: key '%s' must be one string", file.c_str(),
                         name.c_str());
  }
  Result<std::string> text = array->string_at(0);
  if (!text.ok()) return text.status().with_context("%s: key '%s'", file.c_str(), name.c_str());
  return std::move(text).value();
}

std::vector<std::string> dataset_npz_keys() {
  std::vector<std::string> keys = exporter::smplx_motion_keys();
  for (const char* key : {"root_orient", "pose_body", "pose_jaw", "pose_eye", "pose_hand", "label"})
    keys.push_back(key);
  return keys;
}

Result<exporter::NpzArchive> read_dataset_npz(const std::string& path) {
  exporter::NpzReadOptions options;
  options.keys = dataset_npz_keys();
  return exporter::read_npz_file(path.c_str(), options);
}

Status check_npz_fps(double fps, const std::string& file, const std::string& name) {
  const std::string field = file + ": key '" + name + "'";
  const Status status = motion::check_fps(fps, field.c_str());
  return status.is_ok() ? status : Status::error(StatusCode::kInvalidFile, "%s", status.message());
}

}  // namespace t2mx::data
