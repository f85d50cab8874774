// The SHA-256 of a file's bytes: what a model's provenance records of each checkpoint it was
// converted from (converter), and how a tool checks that a model came from a given run.
#pragma once

#include <string>

#include "runtime/core/result.h"

namespace t2mx::platform {

// 64 lowercase hex digits. The file is opened without blocking and must be a regular file
// (regular_file.h); errors name the path.
Result<std::string> sha256_of_file(const std::string& path);

}  // namespace t2mx::platform
