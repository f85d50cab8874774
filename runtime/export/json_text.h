// JSON string literals for the JSON t2mx writes by hand (glTF's JSON chunk, `t2mx inspect
// --json`, the dataset report): one escaping rule everywhere.
#pragma once

#include <string>

namespace t2mx::exporter {

// `s` as a quoted JSON string: '"' and '\' are backslash-escaped, control bytes (< 0x20)
// become \u00XX, every other byte (UTF-8 included) is copied as it is.
std::string json_string(const std::string& s);

}  // namespace t2mx::exporter
