// Scratch files for tests that touch the file system. ctest runs every discovered test as its
// own process, two or more at a time, so a fixed name under the temp folder is shared by
// processes that run at once: one truncates a file another has mapped (SIGBUS) or reads.
// Everything here lives under one directory private to this process, named for the running
// test, and the directory is removed with its contents when the process exits normally.
#pragma once

#include <string>

namespace t2mx::test_support {

// This process's own directory: $TMPDIR (else /tmp)/t2mx-test-<pid>-XXXXXX (mkdtemp), made on
// first use and removed recursively at normal exit. Aborts the test binary if it cannot be made.
const std::string& process_scratch_dir();

// "<process dir>/<Suite>.<Test>/<name>" for the running test ("<Suite>" alone in a suite
// set-up, "process" outside any test). The folder exists; the file is not created. `name` may
// contain '/': the folders on the way are made too.
std::string scratch_path(const std::string& name);

// A fresh, empty folder "<process dir>/<Suite>.<Test>/<name>/" (removed and made again if it
// exists), for tools that write several files.
std::string scratch_folder(const std::string& name);

}  // namespace t2mx::test_support
