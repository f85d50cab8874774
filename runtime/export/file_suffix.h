// Telling file kinds apart by their name's ending (".npz", ".bvh", ...), shared by the
// readers and writers of runtime/export.
#pragma once

#include <cstring>
#include <string>

namespace t2mx::exporter {

// Whether `s` ends with `suffix` (case-sensitive).
inline bool ends_with(const std::string& s, const char* suffix) {
  const std::size_t n = std::strlen(suffix);
  return s.size() >= n && s.compare(s.size() - n, n, suffix) == 0;
}

}  // namespace t2mx::exporter
