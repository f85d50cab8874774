// .npy / .npz: round trips of every dtype in both orders, stored and deflated; the
// corruption table (each malformed input is refused with a message naming the entry and
// field); and interoperability with numpy itself (Debian's /usr/bin/python3).
#include <gtest/gtest.h>
#include <zlib.h>

#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "runtime/export/npy.h"
#include "runtime/export/npz.h"
#include "runtime/export/smplx_motion_files.h"
#include "runtime/export/zip_archive.h"
#include "tests/export/host_programs.h"
#include "tests/export/zip_writer.h"
#include "tests/support/scratch_files.h"

namespace t2mx::exporter {
namespace {

using Bytes = std::vector<std::uint8_t>;

// An array of `dtype` and `shape` whose bytes follow a fixed pattern (distinct per
// element, so any transposition mistake shows).
NpyArray patterned(DType dtype, std::vector<std::int64_t> shape, std::size_t string_length = 0) {
  NpyArray a;
  a.dtype = dtype;
  a.string_length = string_length;
  a.shape = std::move(shape);
  a.data.resize(a.element_count() * a.item_size());
  for (std::size_t i = 0; i < a.data.size(); ++i) a.data[i] = static_cast<std::uint8_t>(i * 7 + 3);
  if (dtype == DType::kBool) {
    for (std::size_t i = 0; i < a.data.size(); ++i) a.data[i] = (i % 3) == 0;
  }
  if (dtype == DType::kUnicode) {  // valid code points: 'a' + i
    for (std::size_t i = 0; i < a.data.size(); i += 4) {
      std::uint32_t cp = 'a' + static_cast<std::uint32_t>((i / 4) % 26);
      std::memcpy(&a.data[i], &cp, 4);
    }
  }
  return a;
}

// A minimal stored-only zip writer, independent of the one under test, so the
// corruption cases can hold arbitrary member bytes with correct CRCs.
Bytes handmade_zip(const std::vector<std::pair<std::string, Bytes>>& members,
                   std::uint16_t method = 0) {
  Bytes out, dir;
  auto put = [](Bytes* b, std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) b->push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  };
  for (const auto& [name, data] : members) {
    std::uint32_t crc =
        static_cast<std::uint32_t>(crc32(0, data.data(), static_cast<uInt>(data.size())));
    std::size_t offset = out.size();
    for (Bytes* b : {&out, &dir}) {
      put(b, b == &out ? 0x04034b50 : 0x02014b50, 4);
      if (b == &dir) put(b, 20, 2);
      put(b, 20, 2);
      put(b, 0, 2);
      put(b, method, 2);
      put(b, 0, 4);
      put(b, crc, 4);
      put(b, data.size(), 4);
      put(b, data.size(), 4);
      put(b, name.size(), 2);
      put(b, 0, 2);
      if (b == &dir) {
        put(b, 0, 6);  // comment length, disk, internal attributes
        put(b, 0, 4);  // external attributes
        put(b, offset, 4);
      }
      b->insert(b->end(), name.begin(), name.end());
      if (b == &out) b->insert(b->end(), data.begin(), data.end());
    }
  }
  std::size_t dir_offset = out.size();
  out.insert(out.end(), dir.begin(), dir.end());
  put(&out, 0x06054b50, 4);
  put(&out, 0, 4);
  put(&out, members.size(), 2);
  put(&out, members.size(), 2);
  put(&out, dir.size(), 4);
  put(&out, dir_offset, 4);
  put(&out, 0, 2);
  return out;
}

// A .npy file with a hand-written header dictionary and `data_bytes` bytes of data.
Bytes handmade_npy(const std::string& dict, std::size_t data_bytes, std::uint8_t major = 1) {
  Bytes out = {0x93, 'N', 'U', 'M', 'P', 'Y', major, 0};
  std::string header = dict;
  header.push_back('\n');
  if (major == 1) {
    out.push_back(static_cast<std::uint8_t>(header.size()));
    out.push_back(static_cast<std::uint8_t>(header.size() >> 8));
  } else {
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(header.size() >> (8 * i)));
  }
  out.insert(out.end(), header.begin(), header.end());
  for (std::size_t i = 0; i < data_bytes; ++i) out.push_back(static_cast<std::uint8_t>(i));
  return out;
}

Bytes good_npy() {
  return handmade_npy("{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), }", 24);
}

TEST(Npy, EveryDtypeRoundTripsInBothOrdersThroughStoredAndDeflatedNpz) {
  struct Case {
    DType dtype;
    std::size_t string_length;
  };
  const Case cases[] = {{DType::kBool, 0},    {DType::kInt8, 0},    {DType::kUInt8, 0},
                        {DType::kInt16, 0},   {DType::kUInt16, 0},  {DType::kInt32, 0},
                        {DType::kUInt32, 0},  {DType::kInt64, 0},   {DType::kUInt64, 0},
                        {DType::kFloat16, 0}, {DType::kFloat32, 0}, {DType::kFloat64, 0},
                        {DType::kUnicode, 5}, {DType::kBytes, 3}};
  for (bool fortran : {false, true}) {
    for (NpzCompression compression : {NpzCompression::kStored, NpzCompression::kDeflate}) {
      NpzArchive archive;
      for (const Case& c : cases) {
        archive.set(dtype_name(c.dtype), patterned(c.dtype, {2, 3, 4}, c.string_length));
      }
      archive.set("scalar", make_float64_scalar(2.5));
      archive.set("empty", make_float32_array({0, 3}, {}));
      // Fortran order is exercised through single .npy files (npz members are always C).
      if (fortran) {
        for (const NpzEntry& e : archive.entries) {
          SCOPED_TRACE(e.name);
          auto bytes = serialize_npy(e.array, NpyWriteOptions{true});
          ASSERT_TRUE(bytes.ok()) << bytes.status().message();
          auto back = parse_npy(bytes->data(), bytes->size(), e.name.c_str());
          ASSERT_TRUE(back.ok()) << back.status().message();
          EXPECT_EQ(back->dtype, e.array.dtype);
          EXPECT_EQ(back->string_length, e.array.string_length);
          EXPECT_EQ(back->shape, e.array.shape);
          EXPECT_EQ(back->data, e.array.data);
        }
        continue;
      }
      auto zip = serialize_npz(archive, compression);
      ASSERT_TRUE(zip.ok()) << zip.status().message();
      auto back = parse_npz(zip->data(), zip->size(), "test.npz");
      ASSERT_TRUE(back.ok()) << back.status().message();
      ASSERT_EQ(back->entries.size(), archive.entries.size());
      EXPECT_TRUE(back->skipped.empty());
      for (std::size_t i = 0; i < archive.entries.size(); ++i) {
        SCOPED_TRACE(archive.entries[i].name);
        EXPECT_EQ(back->entries[i].name, archive.entries[i].name);
        EXPECT_EQ(back->entries[i].array.dtype, archive.entries[i].array.dtype);
        EXPECT_EQ(back->entries[i].array.shape, archive.entries[i].array.shape);
        EXPECT_EQ(back->entries[i].array.data, archive.entries[i].array.data);
      }
    }
  }
}

TEST(Npy, FortranOrderFileHoldsColumnMajorDataAndReadsBackInCOrder) {
  // [[1 2 3] [4 5 6]] in C order; Fortran order stores 1 4 2 5 3 6.
  NpyArray a = make_int32_array({2, 3}, {1, 2, 3, 4, 5, 6});
  auto bytes = serialize_npy(a, NpyWriteOptions{true});
  ASSERT_TRUE(bytes.ok());
  std::string header(bytes->begin() + 10, bytes->end() - 24);
  EXPECT_NE(header.find("'fortran_order': True"), std::string::npos) << header;
  EXPECT_EQ((bytes->size() - 24) % 64, 0u);
  std::int32_t stored[6];
  std::memcpy(stored, bytes->data() + bytes->size() - 24, 24);
  EXPECT_EQ(std::vector<std::int32_t>(stored, stored + 6),
            (std::vector<std::int32_t>{1, 4, 2, 5, 3, 6}));
  auto back = parse_npy(bytes->data(), bytes->size(), "f.npy");
  ASSERT_TRUE(back.ok());
  ASSERT_NE(back->typed<std::int32_t>(), nullptr);
  EXPECT_EQ(std::vector<std::int32_t>(back->typed<std::int32_t>(), back->typed<std::int32_t>() + 6),
            (std::vector<std::int32_t>{1, 2, 3, 4, 5, 6}));
}

TEST(Npy, BigEndianAndVersion2And3HeadersAreRead) {
  for (std::uint8_t major : {1, 2, 3}) {
    Bytes npy = handmade_npy("{'descr': '>i4', 'fortran_order': False, 'shape': (2,), }", 0, major);
    const std::uint8_t data[] = {0, 0, 1, 2, 0xff, 0xff, 0xff, 0xfe};
    npy.insert(npy.end(), data, data + 8);
    auto a = parse_npy(npy.data(), npy.size(), "be.npy");
    ASSERT_TRUE(a.ok()) << a.status().message();
    auto values = a->to_int64();
    ASSERT_TRUE(values.ok());
    EXPECT_EQ(*values, (std::vector<std::int64_t>{0x0102, -2}));
  }
}

TEST(Npy, StringsAndConversionsGiveTheStoredValues) {
  NpyArray s = make_string_scalar("neutral");
  auto text = s.string_at(0);
  ASSERT_TRUE(text.ok());
  EXPECT_EQ(*text, "neutral");
  NpyArray h;
  h.dtype = DType::kFloat16;
  h.shape = {3};
  const std::uint16_t halves[] = {0x3c00, 0xc000, 0x3555};  // 1, -2, 0.33325
  h.data.resize(6);
  std::memcpy(h.data.data(), halves, 6);
  auto f = h.to_float32();
  ASSERT_TRUE(f.ok());
  EXPECT_EQ((*f)[0], 1.0f);
  EXPECT_EQ((*f)[1], -2.0f);
  EXPECT_NEAR((*f)[2], 0.33325f, 1e-5f);
  EXPECT_FALSE(make_float32_array({1}, {1.5f}).to_int64().ok());
}

struct Corruption {
  const char* name;
  Bytes bytes;
  const char* expected;  // a piece of the message that names the field at fault
};

TEST(Npz, CorruptArchivesAreRejectedNamingTheEntryAndField) {
  Bytes good = handmade_zip({{"poses.npy", good_npy()}});
  ASSERT_TRUE(parse_npz(good.data(), good.size(), "good.npz").ok());

  std::vector<Corruption> table;
  table.push_back({"truncated zip", Bytes(good.begin(), good.begin() + good.size() / 2),
                   "end-of-central-directory"});
  table.push_back({"empty file", Bytes(), "too short"});
  {
    Bytes b = good;
    b[30 + 9 + 40] ^= 0x5a;  // a data byte of the member, after the local header + name
    table.push_back({"bad crc", b, "entry 'poses.npy' field 'crc32'"});
  }
  {
    Bytes npy = good_npy();
    npy[1] = 'X';
    table.push_back({"bad npy magic", handmade_zip({{"poses.npy", npy}}),
                     "entry 'poses': not a .npy array (bad magic)"});
  }
  table.push_back(
      {"shape/size mismatch",
       handmade_zip(
           {{"poses.npy",
             handmade_npy("{'descr': '<f4', 'fortran_order': False, 'shape': (3, 4), }", 40)}}),
       "entry 'poses': header field 'shape' (3, 4) of <f4 needs 48 data bytes, the array holds "
       "40"});
  table.push_back(
      {"unsupported dtype",
       handmade_zip(
           {{"poses.npy",
             handmade_npy("{'descr': '<c8', 'fortran_order': False, 'shape': (2,), }", 16)}}),
       "entry 'poses': header field 'descr' is '<c8', an unsupported dtype"});
  table.push_back(
      {"structured dtype",
       handmade_zip(
           {{"poses.npy", handmade_npy("{'descr': [('a', '<f4')], 'fortran_order': False, 'shape': "
                                       "(2,), }",
                                       8)}}),
       "'descr' is a structured dtype"});
  table.push_back(
      {"missing fortran_order",
       handmade_zip({{"poses.npy", handmade_npy("{'descr': '<f4', 'shape': (2,), }", 8)}}),
       "header field 'fortran_order' is missing"});
  table.push_back({"unknown npy version", handmade_zip({{"poses.npy", handmade_npy("{}", 0, 9)}}),
                   "version 9.0"});
  {
    Bytes npy = good_npy();
    npy.resize(20);  // cut inside the header
    table.push_back({"truncated npy header", handmade_zip({{"poses.npy", npy}}), "truncated"});
  }
  table.push_back({"unsupported compression",
                   handmade_zip({{"poses.npy", good_npy()}}, /*method=*/12),
                   "entry 'poses.npy' field 'compression method' is 12"});
  table.push_back({"corrupt deflate stream",
                   handmade_zip({{"poses.npy", Bytes{0xff, 0xff, 0xff, 0xff}}}, /*method=*/8),
                   "entry 'poses.npy': deflate data is corrupt"});
  {
    Bytes b = good;
    std::size_t eocd = b.size() - 22;
    b[eocd + 16] = 0xf0;  // central directory offset far past the end
    b[eocd + 17] = 0xff;
    table.push_back({"directory out of bounds", b, "central directory"});
  }
  {
    Bytes b = good;
    b[0] = 'Q';  // local header signature
    table.push_back({"bad local header", b, "entry 'poses.npy' local header"});
  }

  for (const Corruption& c : table) {
    SCOPED_TRACE(c.name);
    auto r = parse_npz(c.bytes.data(), c.bytes.size(), "bad.npz");
    ASSERT_FALSE(r.ok());
    EXPECT_NE(std::string(r.status().message()).find(c.expected), std::string::npos)
        << "message: " << r.status().message();
    EXPECT_NE(std::string(r.status().message()).find("bad.npz"), std::string::npos)
        << "message: " << r.status().message();
  }
}

TEST(Npz, RandomByteDamageIsAnErrorOrAValidArchiveNeverACrash) {
  NpzArchive archive;
  archive.set("poses", patterned(DType::kFloat32, {4, 6}));
  archive.set("gender", make_string_scalar("male"));
  archive.set("ids", patterned(DType::kInt64, {3, 2}));
  std::mt19937 rng(3);
  for (NpzCompression compression : {NpzCompression::kStored, NpzCompression::kDeflate}) {
    auto zip = serialize_npz(archive, compression);
    ASSERT_TRUE(zip.ok());
    int errors = 0;
    for (int trial = 0; trial < 400; ++trial) {
      Bytes damaged = *zip;
      std::uniform_int_distribution<std::size_t> where(0, damaged.size() - 1);
      int flips = 1 + trial % 4;
      for (int k = 0; k < flips; ++k)
        damaged[where(rng)] ^= static_cast<std::uint8_t>(1 + rng() % 255);
      if (trial % 5 == 0) damaged.resize(where(rng));  // and sometimes cut short
      auto r = parse_npz(damaged.data(), damaged.size(), "damaged.npz");
      if (!r.ok()) {
        ++errors;
        EXPECT_NE(std::string(r.status().message()).find("damaged.npz"), std::string::npos);
      }
    }
    // CRC-32 catches nearly every flip inside data; most trials must fail.
    EXPECT_GT(errors, 300);
  }
}

TEST(Npz, PickledObjectEntriesAreSkippedWithANote) {
  Bytes object_npy =
      handmade_npy("{'descr': '|O', 'fortran_order': False, 'shape': (), }", 12);  // pickle bytes
  Bytes zip = handmade_zip({{"joint2num.npy", object_npy}, {"poses.npy", good_npy()}});
  auto r = parse_npz(zip.data(), zip.size(), "model.npz");
  ASSERT_TRUE(r.ok()) << r.status().message();
  ASSERT_EQ(r->entries.size(), 1u);
  EXPECT_EQ(r->entries[0].name, "poses");
  ASSERT_EQ(r->skipped.size(), 1u);
  EXPECT_NE(r->skipped[0].find("joint2num: dtype object"), std::string::npos) << r->skipped[0];
  EXPECT_EQ(r->find("joint2num"), nullptr);
  ASSERT_NE(r->find("poses"), nullptr);
  EXPECT_EQ(r->find("poses")->shape, (std::vector<std::int64_t>{2, 3}));
}

// Found by adversarial testing: a 1 MB npz with a 1 GB member nobody reads cost 2 GB, because
// every member was inflated. A member outside the keys asked for is not even looked at: here it
// is a broken deflate stream, an error only when read.
TEST(Npz, OnlyTheKeysAskedForAreInflated) {
  const Bytes zip =
      testing::write_zip({{"poses.npy", good_npy(), false}, {"unused.npy", Bytes(100000, 0), true}})
          .bytes;
  // Replace the unused member's stream by garbage of the same length (sizes and CRC stay).
  Bytes damaged = zip;
  Result<ZipArchive> layout = ZipArchive::open(zip.data(), zip.size(), "layout");
  ASSERT_TRUE(layout.ok());
  const ZipEntry& unused = *layout->find("unused.npy");
  for (std::size_t i = 0; i < unused.compressed_size; ++i) damaged[unused.data_offset + i] = 0xff;

  NpzReadOptions options;
  options.keys = {"poses", "trans"};
  Result<NpzArchive> some = parse_npz(damaged.data(), damaged.size(), "big.npz", options);
  ASSERT_TRUE(some.ok()) << some.status().message();
  ASSERT_NE(some->find("poses"), nullptr);
  EXPECT_EQ(some->not_read, std::vector<std::string>{"unused"});
  Result<NpzArchive> all = parse_npz(damaged.data(), damaged.size(), "big.npz");
  ASSERT_FALSE(all.ok());
  EXPECT_NE(std::string(all.status().message()).find("entry 'unused.npy'"), std::string::npos)
      << all.status().message();
}

// Found by adversarial testing: an AMASS file whose 'poses' held Python objects was reported as
// having no 'poses' at all.
TEST(Npz, AKeyHoldingPythonObjectsIsNamedAsSuchNotAsMissing) {
  Bytes object_npy = handmade_npy("{'descr': '|O', 'fortran_order': False, 'shape': (2,), }", 12);
  Bytes zip = handmade_zip({{"poses.npy", object_npy}, {"trans.npy", good_npy()}});
  const std::string path = test_support::scratch_path("objects.npz");
  std::FILE* f = std::fopen(path.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  std::fwrite(zip.data(), 1, zip.size(), f);
  std::fclose(f);
  const float pelvis[3] = {0, 0, 0};
  Result<motion::SmplxSequence> read = read_smplx_motion_file(path.c_str(), pelvis);
  ASSERT_FALSE(read.ok());
  const std::string message = read.status().message();
  EXPECT_NE(message.find("key 'poses' was not read: poses: dtype object (pickled Python objects)"),
            std::string::npos)
      << message;
}

TEST(Npz, NumpyReadsOurFilesAndWeReadNumpysFiles) {
  if (!testing::debian_numpy_available()) GTEST_SKIP() << "/usr/bin/python3 has no numpy";
  NpzArchive ours;
  ours.set("f32", make_float32_array({2, 3}, {0.5f, -1, 2, 3.25f, 4, 5}));
  ours.set("i64", make_int64_array({3}, {-7, 0, 1LL << 40}));
  ours.set("gender", make_string_scalar("female"));
  std::string stored = test_support::scratch_path("ours_stored.npz");
  std::string deflated = test_support::scratch_path("ours_deflated.npz");
  ASSERT_TRUE(write_npz_file(stored.c_str(), ours, NpzCompression::kStored).is_ok());
  ASSERT_TRUE(write_npz_file(deflated.c_str(), ours, NpzCompression::kDeflate).is_ok());
  std::string from_numpy = test_support::scratch_path("numpy");
  std::string script = R"(
import numpy as np, sys
for path in [')" + stored +
                       "', '" + deflated + R"(']:
    d = np.load(path)
    assert sorted(d.files) == ['f32', 'gender', 'i64'], d.files
    assert d['f32'].dtype == np.float32 and d['f32'].shape == (2, 3)
    assert (d['f32'] == np.array([[0.5, -1, 2], [3.25, 4, 5]], np.float32)).all()
    assert d['i64'].dtype == np.int64 and list(d['i64']) == [-7, 0, 1 << 40]
    assert str(d['gender']) == 'female'
base = ')" + from_numpy +
                       R"('
m = np.arange(24, dtype=np.float64).reshape(2, 3, 4) * 0.5
np.savez(base + '_plain.npz', m=m, fm=np.asfortranarray(m), u8=np.arange(5, dtype=np.uint8),
         b=np.array([True, False]), s=np.array(['ab', 'xyz']), obj=np.array([{'a': 1}], dtype=object))
np.savez_compressed(base + '_compressed.npz', m=m, h=np.array([1.5, -2], np.float16),
                    i4=np.array([[1, 2], [3, 4]], np.int32).T)
np.save(base + '_f.npy', np.asfortranarray(m.astype(np.float32)))
print('ok')
)";
  auto run = testing::run_debian_python(script);
  ASSERT_EQ(run.exit_code, 0) << run.output;

  auto plain = read_npz_file((from_numpy + "_plain.npz").c_str());
  ASSERT_TRUE(plain.ok()) << plain.status().message();
  std::vector<double> expected(24);
  for (int i = 0; i < 24; ++i) expected[static_cast<std::size_t>(i)] = i * 0.5;
  for (const char* key : {"m", "fm"}) {
    SCOPED_TRACE(key);
    const NpyArray* m = plain->find(key);
    ASSERT_NE(m, nullptr);
    EXPECT_EQ(m->shape, (std::vector<std::int64_t>{2, 3, 4}));
    auto values = m->to_float64();
    ASSERT_TRUE(values.ok());
    EXPECT_EQ(*values, expected);
  }
  ASSERT_NE(plain->find("u8"), nullptr);
  EXPECT_EQ(plain->find("u8")->to_int64().value(), (std::vector<std::int64_t>{0, 1, 2, 3, 4}));
  EXPECT_EQ(plain->find("b")->to_int64().value(), (std::vector<std::int64_t>{1, 0}));
  EXPECT_EQ(plain->find("s")->string_at(1).value(), "xyz");
  EXPECT_EQ(plain->find("obj"), nullptr);
  ASSERT_EQ(plain->skipped.size(), 1u);

  auto compressed = read_npz_file((from_numpy + "_compressed.npz").c_str());
  ASSERT_TRUE(compressed.ok()) << compressed.status().message();
  EXPECT_EQ(compressed->find("m")->to_float64().value(), expected);
  EXPECT_EQ(compressed->find("h")->to_float32().value(), (std::vector<float>{1.5f, -2.0f}));
  EXPECT_EQ(compressed->find("i4")->to_int64().value(), (std::vector<std::int64_t>{1, 3, 2, 4}));

  auto f = read_npy_file((from_numpy + "_f.npy").c_str());
  ASSERT_TRUE(f.ok()) << f.status().message();
  auto fv = f->to_float64();
  EXPECT_EQ(*fv, expected);
}

}  // namespace
}  // namespace t2mx::exporter
