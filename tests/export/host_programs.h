// Runs host programs (Debian's /usr/bin/python3 with numpy, node with the glTF
// validator) from tests. Also works in the aarch64 build under qemu-aarch64: the
// emulated test calls system(), and the host kernel runs the x86-64 /bin/sh natively.
// LD_LIBRARY_PATH (set by the qemu runner to the arm64 libraries) is cleared for the child.
#pragma once

#include <string>

namespace t2mx::exporter::testing {

struct CommandResult {
  int exit_code = -1;  // -1 when the command could not be started
  std::string output;  // stdout and stderr together
};

// Runs `command` through /bin/sh; captures its output.
CommandResult run_host_command(const std::string& command);

// Writes `script` to a file in the test's scratch folder (tests/support/scratch_files.h) and
// runs it with Debian's /usr/bin/python3 (which has numpy; the python3 first on PATH may not).
CommandResult run_debian_python(const std::string& script);

// True when /usr/bin/python3 can import numpy.
bool debian_numpy_available();

}  // namespace t2mx::exporter::testing
