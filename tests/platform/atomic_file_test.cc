// platform/atomic_file.h: a replacement is all-or-nothing, leaves no temporary, names the
// path the caller gave, and never disturbs a process that has the old file mapped (the
// promise platform/file_mapping.h makes).
#include "platform/atomic_file.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "platform/file_mapping.h"
#include "tests/support/scratch_files.h"

namespace t2mx::platform {
namespace {
namespace fs = std::filesystem;

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::vector<std::string> folder_entries(const std::string& folder) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(folder)) {
    names.push_back(entry.path().filename().string());
  }
  return names;
}

Status write_text(const std::string& path, const std::string& text) {
  return write_file_atomically(path, text.data(), text.size());
}

TEST(AtomicFile, WritesTheWholeFileAndLeavesNoTemporary) {
  const std::string folder = test_support::scratch_folder("out");
  const std::string path = folder + "/model.bin";
  ASSERT_TRUE(write_text(path, "first version").is_ok());
  EXPECT_EQ(read_file(path), "first version");
  ASSERT_TRUE(write_text(path, "second, longer version").is_ok());
  EXPECT_EQ(read_file(path), "second, longer version");
  EXPECT_EQ(folder_entries(folder), std::vector<std::string>{"model.bin"});
}

TEST(AtomicFile, UncommittedWriteLeavesTheOldFileAndNoTemporary) {
  const std::string folder = test_support::scratch_folder("out");
  const std::string path = folder + "/rig.bin";
  ASSERT_TRUE(write_text(path, "old").is_ok());
  {
    Result<AtomicFile> file = AtomicFile::create(path);
    ASSERT_TRUE(file.ok()) << file.status().message();
    ASSERT_TRUE(file->write("new, never committed", 20).is_ok());
    EXPECT_TRUE(fs::exists(file->temporary_path()));
    EXPECT_EQ(file->temporary_path().find(path), 0u) << "the temporary sits beside the target";
  }  // destroyed without commit(): an error on the way
  EXPECT_EQ(read_file(path), "old");
  EXPECT_EQ(folder_entries(folder), std::vector<std::string>{"rig.bin"});
}

TEST(AtomicFile, TwoWritersInOneProcessNeverShareATemporary) {
  const std::string path = test_support::scratch_path("shared.bin");
  Result<AtomicFile> a = AtomicFile::create(path);
  Result<AtomicFile> b = AtomicFile::create(path);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_NE(a->temporary_path(), b->temporary_path());
  ASSERT_TRUE(a->write("aaaa", 4).is_ok());
  ASSERT_TRUE(b->write("bb", 2).is_ok());
  ASSERT_TRUE(a->commit().is_ok());
  ASSERT_TRUE(b->commit().is_ok());
  EXPECT_EQ(read_file(path), "bb");  // the last commit wins, whole
  EXPECT_EQ(a->commit().code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ(a->write("x", 1).code(), StatusCode::kFailedPrecondition);
}

TEST(AtomicFile, ErrorsNameThePathTheCallerGave) {
  const std::string missing = test_support::scratch_path("no/such/folder") + "/x/out.bin";
  const Status status = write_text(missing, "bytes");
  EXPECT_EQ(status.code(), StatusCode::kIoError);
  EXPECT_NE(std::string(status.message()).find(missing), std::string::npos) << status.message();
  EXPECT_EQ(std::string(status.message()).find(".tmp-"), std::string::npos) << status.message();

  const std::string folder = test_support::scratch_folder("a_folder");
  EXPECT_EQ(write_text(folder, "bytes").code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(fs::is_directory(folder));
  EXPECT_EQ(write_text("", "bytes").code(), StatusCode::kInvalidArgument);
}

TEST(AtomicFile, MappedOldFileKeepsItsBytesWhenReplaced) {
  const std::string path = test_support::scratch_path("mapped.bin");
  const std::string old_bytes(3 * 4096 + 17, 'o');   // several pages: a shorter new file would
  ASSERT_TRUE(write_text(path, old_bytes).is_ok());  // SIGBUS an in-place rewrite's reader
  Result<MappedFile> mapped = MappedFile::open(path.c_str());
  ASSERT_TRUE(mapped.ok()) << mapped.status().message();

  ASSERT_TRUE(write_text(path, "short new file").is_ok());
  ASSERT_EQ(mapped->size(), old_bytes.size());
  EXPECT_EQ(std::memcmp(mapped->data(), old_bytes.data(), old_bytes.size()), 0)
      << "the old mapping must still read the old bytes, to its last page";
  Result<MappedFile> fresh = MappedFile::open(path.c_str());
  ASSERT_TRUE(fresh.ok());
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(fresh->data()), fresh->size()),
            "short new file");
}

// Two processes replace one file over and over while this one maps and reads it: every
// mapping holds one complete version, and nothing crashes. (Before atomic writes, a rig
// rewritten in place under a reader's mapping killed the reader with SIGBUS.)
TEST(AtomicFile, ReadersOfAFileOtherProcessesKeepReplacingSeeWholeVersions) {
  const std::string path = test_support::scratch_path("contended.bin");
  const std::string version_a(20000, 'a'), version_b(9000, 'b');
  ASSERT_TRUE(write_text(path, version_a).is_ok());
  pid_t writers[2];
  for (int w = 0; w < 2; ++w) {
    writers[w] = ::fork();
    ASSERT_GE(writers[w], 0);
    if (writers[w] == 0) {
      const std::string& mine = w == 0 ? version_a : version_b;
      for (int i = 0; i < 200; ++i) {
        if (!write_file_atomically(path, mine.data(), mine.size()).is_ok()) ::_exit(1);
      }
      ::_exit(0);
    }
  }
  int seen_a = 0, seen_b = 0, broken = 0;
  for (int i = 0; i < 300; ++i) {
    Result<MappedFile> mapped = MappedFile::open(path.c_str());
    ASSERT_TRUE(mapped.ok()) << mapped.status().message();
    const std::string bytes(reinterpret_cast<const char*>(mapped->data()), mapped->size());
    if (bytes == version_a) {
      ++seen_a;
    } else if (bytes == version_b) {
      ++seen_b;
    } else {
      ++broken;
    }
  }
  for (pid_t writer : writers) {
    int status = 0;
    ASSERT_EQ(::waitpid(writer, &status, 0), writer);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  }
  EXPECT_EQ(broken, 0) << "a reader saw a partial file (" << seen_a << " a, " << seen_b << " b)";
  const std::vector<std::string> left = folder_entries(fs::path(path).parent_path().string());
  EXPECT_EQ(left, std::vector<std::string>{"contended.bin"}) << "no temporary left behind";
}

}  // namespace
}  // namespace t2mx::platform
