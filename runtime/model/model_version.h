// The .t2mx schema version this runtime reads and writes (rules in schemas/t2mx_model.fbs:
// same major = readable; any minor of that major is accepted).
#pragma once

#include <cstdint>

namespace t2mx::model {

constexpr std::uint16_t kSchemaMajor = 2;
constexpr std::uint16_t kSchemaMinor = 0;

// The t2mx release, from CMake's project version (e.g. "0.1.0").
const char* t2mx_version_string();

}  // namespace t2mx::model
