// Per-process scratch directories for tests (see scratch_files.h).
#include "tests/support/scratch_files.h"

#include <gtest/gtest.h>
#include <stdlib.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <system_error>

namespace t2mx::test_support {
namespace fs = std::filesystem;
namespace {

// Owns the directory; the static instance's destructor removes it at exit. Only the process
// that made it removes it (a forked death-test child exits without running destructors, and an
// exec'd one makes its own).
class ProcessScratchDir {
 public:
  ProcessScratchDir() : owner_(::getpid()) {
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern = std::string(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") +
                          "/t2mx-test-" + std::to_string(owner_) + "-XXXXXX";
    if (::mkdtemp(pattern.data()) == nullptr) {
      std::perror(("scratch_files: mkdtemp " + pattern).c_str());
      std::abort();
    }
    path_ = pattern;
  }
  ~ProcessScratchDir() {
    if (::getpid() != owner_) return;
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  const std::string& path() const { return path_; }

 private:
  pid_t owner_;
  std::string path_;
};

std::string running_test_folder() {
  const ::testing::UnitTest* unit = ::testing::UnitTest::GetInstance();
  if (const ::testing::TestInfo* test = unit->current_test_info()) {
    return std::string(test->test_suite_name()) + "." + test->name();
  }
  if (const ::testing::TestSuite* suite = unit->current_test_suite()) return suite->name();
  return "process";
}

// Parameterised tests' names hold '/': keep each test one folder deep.
std::string without_slashes(std::string name) {
  for (char& c : name) {
    if (c == '/') c = '_';
  }
  return name;
}

}  // namespace

const std::string& process_scratch_dir() {
  static const ProcessScratchDir dir;
  return dir.path();
}

std::string scratch_path(const std::string& name) {
  const fs::path path =
      fs::path(process_scratch_dir()) / without_slashes(running_test_folder()) / name;
  fs::create_directories(path.parent_path());
  return path.string();
}

std::string scratch_folder(const std::string& name) {
  const std::string folder = scratch_path(name);
  fs::remove_all(folder);
  fs::create_directories(folder);
  return folder;
}

}  // namespace t2mx::test_support
