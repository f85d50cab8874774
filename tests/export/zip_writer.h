// A zip writer of the tests' own (not the reader under test, runtime/export/zip_archive.h), for
// archives the project's writers never make: zip64 records, unknown extra fields, comments,
// and, patched afterwards, every kind of damage (tests/export/zip_archive_test.cc, npz_test.cc).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace t2mx::exporter::testing {

using Bytes = std::vector<std::uint8_t>;

Bytes raw_deflate(const Bytes& data);
std::uint32_t crc_of(const Bytes& data);

struct Member {
  std::string name;
  Bytes data;
  bool deflate = false;
};

struct ZipLayout {
  Bytes bytes;
  std::vector<std::size_t> local_offsets;  // each member's local header
  std::vector<std::size_t> data_offsets;   // each member's first data byte
  std::vector<std::size_t> central_offsets;
  std::size_t end_offset = 0;  // the (32-bit) end-of-central-directory record
};

// With `zip64`, every size and offset in the central directory and the end record is
// 0xFFFFFFFF and the real values sit in zip64 extra fields and a zip64 end record with its
// locator, as large archives have them. Local headers carry a 4-byte extra field of an unknown
// id, to be skipped.
ZipLayout write_zip(const std::vector<Member>& members, bool zip64 = false,
                    const std::string& comment = "");

// `n` bytes of a pattern that deflate compresses a little.
Bytes patterned(std::size_t n, unsigned seed);

// Writes `v` as `n` little-endian bytes at `at`.
void set_le(Bytes* b, std::size_t at, std::uint64_t v, int n);

}  // namespace t2mx::exporter::testing
