// popen-based runner behind host_programs.h.
#include "tests/export/host_programs.h"
#include "tests/support/scratch_files.h"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <fstream>

namespace t2mx::exporter::testing {

CommandResult run_host_command(const std::string& command) {
  CommandResult result;
  std::string full = "env -u LD_LIBRARY_PATH " + command + " 2>&1";
  std::FILE* pipe = ::popen(full.c_str(), "r");
  if (pipe == nullptr) return result;
  char buffer[4096];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof(buffer), pipe)) > 0) result.output.append(buffer, n);
  int status = ::pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

CommandResult run_debian_python(const std::string& script) {
  std::string path = test_support::scratch_path("script.py");
  {
    std::ofstream out(path);
    out << script;
  }
  return run_host_command("/usr/bin/python3 " + path);
}

bool debian_numpy_available() {
  return run_host_command("/usr/bin/python3 -c 'import numpy'").exit_code == 0;
}

}  // namespace t2mx::exporter::testing
