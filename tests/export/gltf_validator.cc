// Runner for validate_glb.js (see gltf_validator.h).
#include "tests/export/gltf_validator.h"

#include <cstdlib>
#include <sstream>

#include "tests/export/host_programs.h"

namespace t2mx::exporter::testing {

std::vector<std::vector<std::string>> ValidatorReport::all(const std::string& key) const {
  std::vector<std::vector<std::string>> out;
  for (const auto& l : lines) {
    if (!l.empty() && l[0] == key) out.push_back(l);
  }
  return out;
}

int ValidatorReport::number(const std::string& key) const {
  auto l = all(key);
  return l.empty() || l[0].size() < 2 ? -1 : std::atoi(l[0][1].c_str());
}

std::string source_dir() {
  const char* dir = std::getenv("T2MX_SOURCE_DIR");
  return dir != nullptr ? dir : T2MX_EXPORT_TEST_SOURCE_DIR;
}

bool validator_available(std::string* why) {
  if (run_host_command("node --version").exit_code != 0) {
    *why = "node is not on PATH";
    return false;
  }
  std::string package = source_dir() + "/.tools/node_modules/gltf-validator/index.js";
  if (run_host_command("test -f " + package).exit_code != 0) {
    *why = "gltf-validator is not installed at " + package + " (scripts/install-deps.sh)";
    return false;
  }
  return true;
}

ValidatorReport validate_glb(const std::string& glb_path) {
  ValidatorReport report;
  auto run = run_host_command("T2MX_SOURCE_DIR=" + source_dir() + " node " + source_dir() +
                              "/tests/export/validate_glb.js " + glb_path);
  report.exit_code = run.exit_code;
  report.raw = run.output;
  std::istringstream in(run.output);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::vector<std::string> w;
    std::string word;
    while (words >> word) w.push_back(word);
    report.lines.push_back(w);
  }
  return report;
}

}  // namespace t2mx::exporter::testing
