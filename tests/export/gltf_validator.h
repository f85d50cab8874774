// Runs tests/export/validate_glb.js (the Khronos glTF validator under node, plus a re-parse
// of the file's fields) on a .glb and splits its output into lines of words.
#pragma once

#include <string>
#include <vector>

namespace t2mx::exporter::testing {

struct ValidatorReport {
  int exit_code = -1;
  std::string raw;
  std::vector<std::vector<std::string>> lines;

  // Lines whose first word is `key`.
  std::vector<std::vector<std::string>> all(const std::string& key) const;
  // The integer after `key` on its first line, or -1.
  int number(const std::string& key) const;
};

// The repository root: $T2MX_SOURCE_DIR (ctest), else the source tree the test was built from.
std::string source_dir();
// False (with the reason) when node or the validator package is missing.
bool validator_available(std::string* why);
ValidatorReport validate_glb(const std::string& glb_path);

}  // namespace t2mx::exporter::testing
