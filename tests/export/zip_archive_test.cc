// runtime/export/zip_archive.h: stored and deflated members read back byte for byte (zip64
// records, comments and local extra fields included), the corruption table (each malformed
// archive is refused with a message naming the archive and the member, record or offset at
// fault), and an archive written by Python's zipfile (Debian's /usr/bin/python3).
#include "runtime/export/zip_archive.h"

#include <gtest/gtest.h>
#include <unistd.h>
#include <zlib.h>

#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "tests/export/host_programs.h"
#include "tests/export/zip_writer.h"
#include "tests/support/scratch_files.h"

namespace t2mx::exporter {
namespace {

using testing::Bytes;
using testing::crc_of;
using testing::Member;
using testing::patterned;
using testing::raw_deflate;
using testing::set_le;
using testing::write_zip;
using testing::ZipLayout;

std::vector<Member> sample_members() {
  return {{"stored.bin", patterned(300, 5), false},
          {"dir/deflated.bin", patterned(5000, 3), true},
          {"empty.bin", {}, false},
          {"empty_deflated.bin", {}, true}};
}

TEST(ZipArchive, StoredAndDeflatedMembersReadBackByteForByte) {
  const std::vector<Member> members = sample_members();
  for (bool zip64 : {false, true}) {
    SCOPED_TRACE(zip64 ? "zip64" : "zip32");
    const ZipLayout z = write_zip(members, zip64, "an archive comment");
    Result<ZipArchive> zip = ZipArchive::open(z.bytes.data(), z.bytes.size(), "t.zip");
    ASSERT_TRUE(zip.ok()) << zip.status().message();
    ASSERT_EQ(zip->entries().size(), members.size());
    std::vector<std::uint8_t> buffer;
    for (std::size_t i = 0; i < members.size(); ++i) {
      SCOPED_TRACE(members[i].name);
      const ZipEntry& e = zip->entries()[i];
      EXPECT_EQ(e.name, members[i].name);
      EXPECT_EQ(e.method, members[i].deflate ? kZipMethodDeflate : kZipMethodStored);
      EXPECT_EQ(e.uncompressed_size, members[i].data.size());
      EXPECT_EQ(e.local_header_offset, z.local_offsets[i]);
      EXPECT_EQ(e.data_offset, z.data_offsets[i]);
      EXPECT_EQ(zip->find(members[i].name), &e);
      Result<ZipBytes> bytes = zip->read(e, &buffer);
      ASSERT_TRUE(bytes.ok()) << bytes.status().message();
      EXPECT_EQ(Bytes(bytes->data, bytes->data + bytes->size), members[i].data);
    }
    EXPECT_EQ(zip->find("missing.bin"), nullptr);
    // Deflated data is really smaller; stored members are views into the archive itself.
    EXPECT_LT(zip->entries()[1].compressed_size, 5000u);
    Result<ZipBytes> view = zip->view(zip->entries()[0]);
    ASSERT_TRUE(view.ok());
    EXPECT_EQ(view->data, z.bytes.data() + z.data_offsets[0]);
    Result<ZipBytes> through_read = zip->read(zip->entries()[0], &buffer);
    ASSERT_TRUE(through_read.ok());
    EXPECT_EQ(through_read->data, view->data);
  }
}

TEST(ZipArchive, ViewRefusesADeflatedMemberNamingIt) {
  const ZipLayout z = write_zip(sample_members());
  Result<ZipArchive> zip = ZipArchive::open(z.bytes.data(), z.bytes.size(), "t.zip");
  ASSERT_TRUE(zip.ok());
  Result<ZipBytes> view = zip->view(*zip->find("dir/deflated.bin"));
  ASSERT_FALSE(view.ok());
  EXPECT_EQ(view.status().code(), StatusCode::kUnsupportedVersion);
  EXPECT_NE(
      std::string(view.status().message()).find("t.zip: entry 'dir/deflated.bin' is compressed"),
      std::string::npos)
      << view.status().message();
}

TEST(ZipArchive, EmptyArchiveHasNoEntries) {
  const ZipLayout z = write_zip({});
  ASSERT_EQ(z.bytes.size(), 22u);
  Result<ZipArchive> zip = ZipArchive::open(z.bytes.data(), z.bytes.size(), "t.zip");
  ASSERT_TRUE(zip.ok()) << zip.status().message();
  EXPECT_TRUE(zip->entries().empty());
  EXPECT_TRUE(ZipArchive::has_end_record(z.bytes.data(), z.bytes.size()));
  const std::uint8_t not_zip[40] = {1, 2, 3};
  EXPECT_FALSE(ZipArchive::has_end_record(not_zip, sizeof(not_zip)));
}

struct Corruption {
  const char* name;
  Bytes bytes;
  std::string expected;  // a piece of the message naming what is at fault
  StatusCode code = StatusCode::kInvalidFile;
};

TEST(ZipArchive, CorruptArchivesAreRefusedNamingTheMemberOrOffset) {
  const ZipLayout good =
      write_zip({{"a.bin", patterned(64, 5), false}, {"b.bin", patterned(2000, 3), true}});
  const ZipLayout good64 = write_zip({{"a.bin", patterned(64, 5), false}}, /*zip64=*/true);
  const std::size_t a_central = good.central_offsets[0];
  const std::size_t b_central = good.central_offsets[1];
  std::vector<Corruption> table;
  table.push_back({"empty", Bytes(), "0 bytes, too short"});
  table.push_back({"truncated to half",
                   Bytes(good.bytes.begin(), good.bytes.begin() + good.bytes.size() / 2),
                   "no zip end-of-central-directory record"});
  table.push_back({"last byte cut", Bytes(good.bytes.begin(), good.bytes.end() - 1),
                   "no zip end-of-central-directory record"});
  {
    Bytes b = good.bytes;
    b[good.end_offset] = 'Q';
    table.push_back({"bad end record signature", b, "no zip end-of-central-directory record"});
  }
  {
    Bytes b = good.bytes;
    set_le(&b, good.end_offset + 4, 1, 2);
    table.push_back({"multi-disk", b, "multi-disk"});
  }
  {
    Bytes b = good.bytes;
    set_le(&b, good.end_offset + 16, 0xFFFFF0, 4);
    table.push_back({"directory out of range", b, "central directory (offset 16777200"});
  }
  {
    Bytes b = good.bytes;
    b[b_central] = 'Q';
    table.push_back({"bad central signature", b, "central directory record 1 (offset "});
  }
  {
    Bytes b = good.bytes;
    set_le(&b, good.end_offset + 8, 3, 2);
    set_le(&b, good.end_offset + 10, 3, 2);
    table.push_back({"more entries than records", b, "the central directory claims 3 members"});
  }
  {
    Bytes b = good.bytes;
    set_le(&b, a_central + 28, 60000, 2);  // name length
    table.push_back({"record past the directory", b, "record 0 (offset "});
  }
  {
    Bytes b = good.bytes;
    b[good.local_offsets[1]] = 'Q';
    table.push_back(
        {"bad local signature", b,
         ("entry 'b.bin' local header at offset " + std::to_string(good.local_offsets[1]))});
  }
  {
    Bytes b = good.bytes;
    set_le(&b, a_central + 42, 0x7FFFFF, 4);
    table.push_back(
        {"local header out of range", b, "entry 'a.bin' local header at offset 8388607"});
  }
  {
    Bytes b = good.bytes;
    set_le(&b, b_central + 20, 0x7FFFFF, 4);  // compressed size
    table.push_back({"member data out of range", b, "entry 'b.bin' data (8388607 bytes at offset"});
  }
  {
    Bytes b = good.bytes;
    b[good.data_offsets[0] + 10] ^= 0x20;
    table.push_back({"bad crc, stored", b, "entry 'a.bin' field 'crc32'"});
  }
  {
    Bytes b = good.bytes;
    b[b_central + 16] ^= 0x01;
    table.push_back({"bad crc, deflated", b, "entry 'b.bin' field 'crc32'"});
  }
  {
    Bytes b = good.bytes;
    set_le(&b, b_central + 24, 1999, 4);  // uncompressed size one short
    table.push_back(
        {"inflates longer than recorded", b, "entry 'b.bin': deflate data is corrupt or longer"});
  }
  {
    Bytes b = good.bytes;
    set_le(&b, b_central + 24, 2001, 4);
    table.push_back({"inflates shorter than recorded", b, "entry 'b.bin' inflates to 2000 bytes"});
  }
  {
    Bytes b = good.bytes;
    set_le(&b, b_central + 24, 100000000, 4);
    table.push_back({"impossible ratio", b, "entry 'b.bin' field 'uncompressed size' 100000000"});
  }
  {
    Bytes b = good.bytes;
    for (std::size_t i = 0; i < 8; ++i) b[good.data_offsets[1] + i] = 0xff;
    table.push_back({"corrupt deflate stream", b, "entry 'b.bin': deflate data is corrupt"});
  }
  {
    Bytes b = good.bytes;
    set_le(&b, a_central + 10, 12, 2);
    table.push_back({"unsupported method", b, "entry 'a.bin' field 'compression method' is 12",
                     StatusCode::kUnsupportedVersion});
  }
  {
    Bytes b = good.bytes;
    set_le(&b, a_central + 8, 1, 2);
    table.push_back(
        {"encrypted", b, "entry 'a.bin' is encrypted", StatusCode::kUnsupportedVersion});
  }
  {
    Bytes b = good.bytes;
    set_le(&b, a_central + 20, 63, 4);
    table.push_back(
        {"stored sizes differ", b, "entry 'a.bin' is stored but field 'compressed size' 63"});
  }
  {
    Bytes b = good64.bytes;
    const std::size_t locator = good64.end_offset - 20;
    set_le(&b, locator + 8, 0x7FFFFFFF, 8);
    table.push_back({"zip64 record out of range", b,
                     "zip64 end-of-central-directory record at offset 2147483647"});
  }
  {
    Bytes b = good64.bytes;
    b[good64.end_offset - 20] = 'Q';  // locator signature
    table.push_back({"zip64 locator missing", b, "needs zip64 but there is no zip64 locator"});
  }
  {
    Bytes b = good64.bytes;
    set_le(&b, good64.central_offsets[0] + 46 + 5, 0x0002, 2);  // the extra field's id
    table.push_back({"zip64 extra missing", b, "entry 'a.bin': sizes need a zip64 extra field"});
  }

  for (const Corruption& c : table) {
    SCOPED_TRACE(c.name);
    Status status = Status::success();
    Result<ZipArchive> zip = ZipArchive::open(c.bytes.data(), c.bytes.size(), "bad.zip");
    if (!zip.ok()) {
      status = zip.status();
    } else {
      std::vector<std::uint8_t> buffer;
      for (const ZipEntry& e : zip->entries()) {
        Result<ZipBytes> bytes = zip->read(e, &buffer);
        if (!bytes.ok()) {
          status = bytes.status();
          break;
        }
      }
    }
    ASSERT_FALSE(status.is_ok());
    EXPECT_EQ(status.code(), c.code) << status.message();
    const std::string message = status.message();
    EXPECT_EQ(message.rfind("bad.zip: ", 0), 0u) << message;
    EXPECT_NE(message.find(c.expected), std::string::npos) << message;
  }
}

TEST(ZipArchive, ReadsWhatPythonsZipfileWrites) {
  if (::access("/usr/bin/python3", X_OK) != 0) GTEST_SKIP() << "no /usr/bin/python3";
  const std::string path = test_support::scratch_path("python.zip");
  const std::string script = R"(
import zipfile
with zipfile.ZipFile(')" + path +
                             R"(', 'w') as z:
    z.writestr('stored.txt', b'hello zip ' * 40, compress_type=zipfile.ZIP_STORED)
    z.writestr('sub/deflated.bin', bytes(range(256)) * 64, compress_type=zipfile.ZIP_DEFLATED)
    z.writestr('empty', b'')
    with z.open('forced64.bin', 'w', force_zip64=True) as f:
        f.write(b'zip64 local extra ' * 10)
    z.comment = b'written by python zipfile'
print('ok')
)";
  const testing::CommandResult run = testing::run_debian_python(script);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  std::ifstream in(path, std::ios::binary);
  const Bytes bytes((std::istreambuf_iterator<char>(in)), {});
  Result<ZipArchive> zip = ZipArchive::open(bytes.data(), bytes.size(), path.c_str());
  ASSERT_TRUE(zip.ok()) << zip.status().message();
  ASSERT_EQ(zip->entries().size(), 4u);
  Bytes binary;
  for (int i = 0; i < 64; ++i) {
    for (int v = 0; v < 256; ++v) binary.push_back(static_cast<std::uint8_t>(v));
  }
  auto text = [](const std::string& s, int times) {
    Bytes b;
    for (int i = 0; i < times; ++i) b.insert(b.end(), s.begin(), s.end());
    return b;
  };
  const std::pair<const char*, Bytes> expected[] = {
      {"stored.txt", text("hello zip ", 40)},
      {"sub/deflated.bin", binary},
      {"empty", {}},
      {"forced64.bin", text("zip64 local extra ", 10)}};
  std::vector<std::uint8_t> buffer;
  for (const auto& [name, data] : expected) {
    SCOPED_TRACE(name);
    const ZipEntry* e = zip->find(name);
    ASSERT_NE(e, nullptr);
    Result<ZipBytes> got = zip->read(*e, &buffer);
    ASSERT_TRUE(got.ok()) << got.status().message();
    EXPECT_EQ(Bytes(got->data, got->data + got->size), data);
  }
  EXPECT_EQ(zip->find("sub/deflated.bin")->method, kZipMethodDeflate);
  EXPECT_EQ(zip->find("stored.txt")->method, kZipMethodStored);
}

// Found by adversarial testing: a 510 KB npz whose central directory named one deflate stream
// under many names inflated it once per name (3.7 GB RSS, then an abort).
TEST(ZipArchive, CentralEntriesSharingOneStreamAreRefused) {
  const ZipLayout one = write_zip({{"a.npy", Bytes(200000, 0), true}});
  // The same archive with its one central record repeated under other names, every copy
  // pointing at the same local header and stream.
  const std::size_t record = one.end_offset - one.central_offsets[0];
  Bytes b(one.bytes.begin(), one.bytes.begin() + static_cast<std::ptrdiff_t>(one.end_offset));
  const Bytes central(b.begin() + static_cast<std::ptrdiff_t>(one.central_offsets[0]), b.end());
  for (char c : {'b', 'c', 'd'}) {
    Bytes copy = central;
    copy[46] = static_cast<std::uint8_t>(c);  // the name's first byte
    b.insert(b.end(), copy.begin(), copy.end());
  }
  const std::size_t end = b.size();
  b.insert(b.end(), one.bytes.begin() + static_cast<std::ptrdiff_t>(one.end_offset),
           one.bytes.end());
  set_le(&b, end + 8, 4, 2);
  set_le(&b, end + 10, 4, 2);
  set_le(&b, end + 12, 4 * record, 4);
  Result<ZipArchive> zip = ZipArchive::open(b.data(), b.size(), "bomb.npz");
  ASSERT_FALSE(zip.ok());
  EXPECT_EQ(zip.status().code(), StatusCode::kInvalidFile);
  EXPECT_NE(
      std::string(zip.status().message()).find("bomb.npz: members 'a.npy' and 'b.npy' overlap"),
      std::string::npos)
      << zip.status().message();
}

// numpy reads the last of two members with one name, this reader read the first: the same file
// meant two different motions.
TEST(ZipArchive, TwoMembersOfOneNameAreRefused) {
  const ZipLayout z = write_zip({{"poses.npy", patterned(64, 3), false},
                                 {"trans.npy", patterned(64, 5), false},
                                 {"poses.npy", patterned(64, 7), false}});
  Result<ZipArchive> zip = ZipArchive::open(z.bytes.data(), z.bytes.size(), "twice.npz");
  ASSERT_FALSE(zip.ok());
  EXPECT_NE(std::string(zip.status().message()).find("member name 'poses.npy' appears twice"),
            std::string::npos)
      << zip.status().message();
}

TEST(ZipArchive, AMemberCountTheDirectoryCannotHoldIsRefused) {
  ZipLayout z = write_zip({{"a.bin", patterned(10, 3), false}});
  set_le(&z.bytes, z.end_offset + 8, 60000, 2);
  set_le(&z.bytes, z.end_offset + 10, 60000, 2);
  Result<ZipArchive> zip = ZipArchive::open(z.bytes.data(), z.bytes.size(), "count.zip");
  ASSERT_FALSE(zip.ok());
  EXPECT_NE(std::string(zip.status().message()).find("claims 60000 members"), std::string::npos)
      << zip.status().message();
}

TEST(ZipArchive, InflationStaysWithinThePerMemberAndTotalLimits) {
  const ZipLayout z = write_zip({{"a.bin", Bytes(6000, 1), true}, {"b.bin", Bytes(6000, 2), true}});
  ZipLimits limits;
  limits.max_inflated_member_bytes = 5000;
  {
    Result<ZipArchive> zip = ZipArchive::open(z.bytes.data(), z.bytes.size(), "big.zip", limits);
    ASSERT_TRUE(zip.ok()) << zip.status().message();
    std::vector<std::uint8_t> buffer;
    Result<ZipBytes> a = zip->read(zip->entries()[0], &buffer);
    ASSERT_FALSE(a.ok());
    EXPECT_EQ(a.status().code(), StatusCode::kOutOfRange);
    EXPECT_NE(std::string(a.status().message()).find("more than the 5000 a member may"),
              std::string::npos)
        << a.status().message();
    EXPECT_TRUE(buffer.empty());  // refused before allocating
  }
  limits.max_inflated_member_bytes = 10000;
  limits.max_inflated_total_bytes = 10000;
  Result<ZipArchive> zip = ZipArchive::open(z.bytes.data(), z.bytes.size(), "big.zip", limits);
  ASSERT_TRUE(zip.ok());
  std::vector<std::uint8_t> buffer;
  ASSERT_TRUE(zip->read(zip->entries()[0], &buffer).ok());
  EXPECT_EQ(zip->inflated_bytes(), 6000u);
  Result<ZipBytes> b = zip->read(zip->entries()[1], &buffer);
  ASSERT_FALSE(b.ok());
  EXPECT_EQ(b.status().code(), StatusCode::kOutOfRange);
  EXPECT_NE(std::string(b.status().message()).find("past 10000"), std::string::npos)
      << b.status().message();
}

}  // namespace
}  // namespace t2mx::exporter
