// Typed access to the arrays of an `.npz` the dataset readers need, with errors that name the
// file and the key: a (T, width) matrix, a vector, a scalar, a string.
#pragma once

#include <string>
#include <vector>

#include "runtime/core/result.h"
#include "runtime/export/npz.h"

namespace t2mx::data {

// The float values of key `name` as rows of `width` columns (a 2-d array (T, width)); `rows`
// receives T, at most motion::kMaxFrames (rows are frames in every reader). width 0 accepts any
// width and `width_out` receives it. Non-finite values are an error. A key that holds Python
// objects is named as such, not as missing. kInvalidFile: "<file>: key '<name>' ...".
Result<std::vector<float>> npz_matrix(const exporter::NpzArchive& archive, const std::string& file,
                                      const std::string& name, int width, int* rows,
                                      int* width_out = nullptr);

// A 1-d (or 0-d) array as floats.
Result<std::vector<float>> npz_vector(const exporter::NpzArchive& archive, const std::string& file,
                                      const std::string& name);

// A scalar (any numeric 0-d or one-element array).
Result<double> npz_scalar(const exporter::NpzArchive& archive, const std::string& file,
                          const std::string& name);

// A string scalar (numpy '<U' or '|S').
Result<std::string> npz_string(const exporter::NpzArchive& archive, const std::string& file,
                               const std::string& name);

// Every key a dataset reader (t2mx motion, AMASS with `poses` or split keys, face-only) reads:
// read_npz_file with these inflates no other member.
std::vector<std::string> dataset_npz_keys();

// read_npz_file(path) of dataset_npz_keys().
Result<exporter::NpzArchive> read_dataset_npz(const std::string& path);

// A frame rate read from key `name` within motion_limits.h's [1, 1000] fps.
Status check_npz_fps(double fps, const std::string& file, const std::string& name);

}  // namespace t2mx::data
