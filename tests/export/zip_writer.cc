// The tests' own zip writer (see zip_writer.h).
#include "tests/export/zip_writer.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cstring>

namespace t2mx::exporter::testing {
namespace {

void put(Bytes* b, std::uint64_t v, int n) {
  for (int i = 0; i < n; ++i) b->push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

}  // namespace

Bytes raw_deflate(const Bytes& data) {
  z_stream z;
  std::memset(&z, 0, sizeof(z));
  EXPECT_EQ(deflateInit2(&z, 9, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY), Z_OK);
  Bytes out(deflateBound(&z, static_cast<uLong>(data.size())));
  z.next_in = const_cast<Bytef*>(data.data());
  z.avail_in = static_cast<uInt>(data.size());
  z.next_out = out.data();
  z.avail_out = static_cast<uInt>(out.size());
  EXPECT_EQ(deflate(&z, Z_FINISH), Z_STREAM_END);
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}

std::uint32_t crc_of(const Bytes& data) {
  return static_cast<std::uint32_t>(crc32(0, data.data(), static_cast<uInt>(data.size())));
}

ZipLayout write_zip(const std::vector<Member>& members, bool zip64, const std::string& comment) {
  ZipLayout z;
  Bytes& out = z.bytes;
  Bytes dir;
  for (const Member& m : members) {
    const Bytes packed = m.deflate ? raw_deflate(m.data) : m.data;
    const std::uint32_t crc = crc_of(m.data);
    z.local_offsets.push_back(out.size());
    put(&out, 0x04034b50, 4);
    put(&out, 20, 2);
    put(&out, 0, 2);
    put(&out, m.deflate ? 8 : 0, 2);
    put(&out, 0, 4);
    put(&out, crc, 4);
    put(&out, packed.size(), 4);
    put(&out, m.data.size(), 4);
    put(&out, m.name.size(), 2);
    put(&out, 4, 2);  // a 4-byte extra field of an unknown id, to be skipped
    out.insert(out.end(), m.name.begin(), m.name.end());
    put(&out, 0xcafe, 2);
    put(&out, 0, 2);
    z.data_offsets.push_back(out.size());
    out.insert(out.end(), packed.begin(), packed.end());

    z.central_offsets.push_back(dir.size());
    put(&dir, 0x02014b50, 4);
    put(&dir, zip64 ? 45 : 20, 2);
    put(&dir, zip64 ? 45 : 20, 2);
    put(&dir, 0, 2);
    put(&dir, m.deflate ? 8 : 0, 2);
    put(&dir, 0, 4);
    put(&dir, crc, 4);
    put(&dir, zip64 ? 0xFFFFFFFFu : packed.size(), 4);
    put(&dir, zip64 ? 0xFFFFFFFFu : m.data.size(), 4);
    put(&dir, m.name.size(), 2);
    put(&dir, zip64 ? 28 : 0, 2);
    put(&dir, 0, 6);  // comment length, disk, internal attributes
    put(&dir, 0, 4);  // external attributes
    put(&dir, zip64 ? 0xFFFFFFFFu : z.local_offsets.back(), 4);
    dir.insert(dir.end(), m.name.begin(), m.name.end());
    if (zip64) {  // uncompressed, compressed, local offset: the order the format fixes
      put(&dir, 0x0001, 2);
      put(&dir, 24, 2);
      put(&dir, m.data.size(), 8);
      put(&dir, packed.size(), 8);
      put(&dir, z.local_offsets.back(), 8);
    }
  }
  const std::size_t dir_offset = out.size();
  for (std::size_t& c : z.central_offsets) c += dir_offset;
  out.insert(out.end(), dir.begin(), dir.end());
  if (zip64) {
    const std::size_t record = out.size();
    put(&out, 0x06064b50, 4);
    put(&out, 44, 8);  // size of the rest of the record
    put(&out, 45, 2);
    put(&out, 45, 2);
    put(&out, 0, 8);  // disk numbers
    put(&out, members.size(), 8);
    put(&out, members.size(), 8);
    put(&out, dir.size(), 8);
    put(&out, dir_offset, 8);
    put(&out, 0x07064b50, 4);
    put(&out, 0, 4);
    put(&out, record, 8);
    put(&out, 1, 4);
  }
  z.end_offset = out.size();
  put(&out, 0x06054b50, 4);
  put(&out, 0, 4);
  put(&out, zip64 ? 0xFFFF : members.size(), 2);
  put(&out, zip64 ? 0xFFFF : members.size(), 2);
  put(&out, zip64 ? 0xFFFFFFFFu : dir.size(), 4);
  put(&out, zip64 ? 0xFFFFFFFFu : dir_offset, 4);
  put(&out, comment.size(), 2);
  out.insert(out.end(), comment.begin(), comment.end());
  return z;
}

Bytes patterned(std::size_t n, unsigned seed) {
  Bytes b(n);
  for (std::size_t i = 0; i < n; ++i) b[i] = static_cast<std::uint8_t>((i * seed) % 7 + i / 97);
  return b;
}

void set_le(Bytes* b, std::size_t at, std::uint64_t v, int n) {
  for (int i = 0; i < n; ++i) (*b)[at + i] = static_cast<std::uint8_t>(v >> (8 * i));
}

}  // namespace t2mx::exporter::testing
