#include "platform/file_mapping.h"
#include "platform/regular_file.h"
#include "tests/support/fifo_input.h"
#include "tests/support/scratch_files.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <utility>

namespace t2mx::platform {
namespace {

TEST(MappedFile, MapsWholeFileAtPageAlignedBase) {
  std::string path = test_support::scratch_path("map.bin");
  FILE* f = std::fopen(path.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  const char text[] = "t2mx mapped bytes";
  std::fwrite(text, 1, sizeof text, f);
  std::fclose(f);

  Result<MappedFile> mapped = MappedFile::open(path.c_str());
  ASSERT_TRUE(mapped.ok()) << mapped.status().message();
  EXPECT_EQ(mapped->size(), sizeof text);
  EXPECT_EQ(std::memcmp(mapped->data(), text, sizeof text), 0);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(mapped->data()) % 4096, 0u);

  MappedFile moved = std::move(mapped).value();
  EXPECT_EQ(moved.size(), sizeof text);
  std::remove(path.c_str());
}

TEST(MappedFile, MissingFileIsNotFoundAndNamesThePath) {
  Result<MappedFile> mapped = MappedFile::open("/nonexistent/t2mx/model.t2mx");
  ASSERT_FALSE(mapped.ok());
  EXPECT_EQ(mapped.status().code(), StatusCode::kNotFound);
  EXPECT_NE(std::string(mapped.status().message()).find("/nonexistent/t2mx/model.t2mx"),
            std::string::npos);
}

TEST(MappedFile, EmptyFileAndDirectoryAreInvalid) {
  std::string path = test_support::scratch_path("empty.bin");
  std::fclose(std::fopen(path.c_str(), "wb"));
  EXPECT_EQ(MappedFile::open(path.c_str()).status().code(), StatusCode::kInvalidFile);
  std::remove(path.c_str());
  EXPECT_EQ(MappedFile::open("/").status().code(), StatusCode::kInvalidFile);
  EXPECT_EQ(MappedFile::open(nullptr).status().code(), StatusCode::kInvalidArgument);
}

// A FIFO as input used to block open() until a writer came: now refused at once, naming it.
TEST(MappedFile, FifoIsRefusedWithoutBlocking) {
  Status status = test_support::read_from_fifo("input.t2mx", [](const std::string& path) {
    return MappedFile::open(path.c_str()).status();
  });
  EXPECT_EQ(status.code(), StatusCode::kInvalidFile) << status.message();
  EXPECT_NE(std::string(status.message()).find("is not a regular file (a FIFO)"), std::string::npos)
      << status.message();
}

TEST(RegularFile, ReadsWholeFileAndRefusesOneOverTheLimit) {
  const std::string path = test_support::scratch_path("text.txt");
  std::FILE* f = std::fopen(path.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  std::fputs("walk forward\n", f);
  std::fclose(f);
  Result<std::string> text = read_regular_file(path.c_str(), 100);
  ASSERT_TRUE(text.ok()) << text.status().message();
  EXPECT_EQ(*text, "walk forward\n");
  Result<std::string> refused = read_regular_file(path.c_str(), 5);
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.status().code(), StatusCode::kOutOfRange);
  EXPECT_TRUE(is_regular_file(path.c_str()));
  EXPECT_FALSE(is_regular_file("/"));
  Status fifo = test_support::read_from_fifo(
      "text.fifo", [](const std::string& p) { return read_regular_file(p.c_str(), 100).status(); });
  EXPECT_EQ(fifo.code(), StatusCode::kInvalidFile) << fifo.message();
}

}  // namespace
}  // namespace t2mx::platform
