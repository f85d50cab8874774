// Runs the built `t2mx-convert model ...` for the converter's tests, and reads a file back.
#pragma once

#include <cstdint>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "tests/export/host_programs.h"

namespace t2mx::converter::testing {

inline exporter::testing::CommandResult convert(const std::string& args) {
  return exporter::testing::run_host_command(std::string(T2MX_CONVERT_PROGRAM) + " model " + args);
}

inline std::vector<std::uint8_t> read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in),
                                   std::istreambuf_iterator<char>());
}

}  // namespace t2mx::converter::testing
