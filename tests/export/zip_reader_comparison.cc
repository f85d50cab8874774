// Measures the decision of runtime/export/README.md ("libzip or our zip reader"): the same
// archives through both readers, from memory. Prints, per reader, the time to open an npz and
// read every member (stored and deflated; median of 15 runs) and what each does with the
// archives adversarial testing made (one deflate stream under many names, a name used twice,
// a member claiming 3 GiB, damaged CRC). Built with the benchmarks when Debian's libzip-dev is
// installed; never run by ctest: `build/host-release/tests/export/zip_reader_comparison`.
#include <zip.h>
#include <zlib.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "runtime/export/npz.h"
#include "runtime/export/zip_archive.h"
#include "tests/export/zip_writer.h"

namespace t2mx::exporter {
namespace {

using testing::Bytes;

struct Outcome {
  bool opened = false;
  int members_read = 0;
  std::uint64_t bytes_out = 0;
  std::string error;
};

Outcome read_with_ours(const Bytes& zip) {
  Outcome o;
  Result<ZipArchive> archive = ZipArchive::open(zip.data(), zip.size(), "ours");
  if (!archive.ok()) {
    o.error = archive.status().message();
    return o;
  }
  o.opened = true;
  std::vector<std::uint8_t> buffer;
  for (const ZipEntry& e : archive->entries()) {
    Result<ZipBytes> bytes = archive->read(e, &buffer);
    if (!bytes.ok()) {
      o.error = bytes.status().message();
      return o;
    }
    ++o.members_read;
    o.bytes_out += bytes->size;
  }
  return o;
}

Outcome read_with_libzip(const Bytes& zip) {
  Outcome o;
  zip_error_t error;
  zip_error_init(&error);
  zip_source_t* source = zip_source_buffer_create(zip.data(), zip.size(), 0, &error);
  zip_t* archive =
      source ? zip_open_from_source(source, ZIP_RDONLY | ZIP_CHECKCONS, &error) : nullptr;
  if (archive == nullptr) {
    o.error = zip_error_strerror(&error);
    if (source) zip_source_free(source);
    zip_error_fini(&error);
    return o;
  }
  o.opened = true;
  std::vector<std::uint8_t> buffer(1 << 16);
  const zip_int64_t n = zip_get_num_entries(archive, 0);
  for (zip_int64_t i = 0; i < n; ++i) {
    zip_file_t* file = zip_fopen_index(archive, static_cast<zip_uint64_t>(i), 0);
    if (file == nullptr) {
      o.error = zip_strerror(archive);
      break;
    }
    zip_int64_t got;
    bool failed = false;
    while ((got = zip_fread(file, buffer.data(), buffer.size())) > 0) {
      o.bytes_out += static_cast<std::uint64_t>(got);
      // Stop a bomb before it takes minutes: what matters is that libzip keeps inflating.
      if (o.bytes_out > (std::uint64_t{4} << 30)) break;
    }
    if (got < 0) {
      o.error = zip_file_strerror(file);
      failed = true;
    }
    zip_fclose(file);
    if (failed) break;
    ++o.members_read;
  }
  zip_close(archive);
  zip_error_fini(&error);
  return o;
}

double median_ms(const std::function<void()>& run) {
  std::vector<double> ms;
  for (int i = 0; i < 15; ++i) {
    const auto start = std::chrono::steady_clock::now();
    run();
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                     .count());
  }
  std::sort(ms.begin(), ms.end());
  return ms[ms.size() / 2];
}

Bytes motion_npz(NpzCompression compression) {
  // An AMASS-sized take: 2000 frames x 165 float64 poses, plus trans and betas.
  std::vector<double> poses(2000 * 165), trans(2000 * 3);
  for (std::size_t i = 0; i < poses.size(); ++i) poses[i] = 0.001 * static_cast<double>(i % 977);
  for (std::size_t i = 0; i < trans.size(); ++i) trans[i] = 0.01 * static_cast<double>(i % 131);
  NpzArchive a;
  a.set("poses", make_float64_array({2000, 165}, poses));
  a.set("trans", make_float64_array({2000, 3}, trans));
  a.set("betas", make_float64_array({16}, std::vector<double>(16, 0.5)));
  return serialize_npz(a, compression).value();
}

Bytes shared_stream_bomb() {
  // One 2 MB deflated member, its central record repeated under 50 names.
  const testing::ZipLayout one = testing::write_zip({{"a.npy", Bytes(2u << 20, 0), true}});
  const std::size_t record = one.end_offset - one.central_offsets[0];
  Bytes b(one.bytes.begin(), one.bytes.begin() + static_cast<long>(one.end_offset));
  const Bytes central(b.begin() + static_cast<long>(one.central_offsets[0]), b.end());
  for (int k = 1; k < 50; ++k) {
    Bytes copy = central;
    copy[46] = static_cast<std::uint8_t>('A' + k % 26);  // a unique name per copy
    copy[47] = static_cast<std::uint8_t>('a' + k / 26);
    b.insert(b.end(), copy.begin(), copy.end());
  }
  const std::size_t end = b.size();
  b.insert(b.end(), one.bytes.begin() + static_cast<long>(one.end_offset), one.bytes.end());
  testing::set_le(&b, end + 8, 50, 2);
  testing::set_le(&b, end + 10, 50, 2);
  testing::set_le(&b, end + 12, 50 * record, 4);
  return b;
}

Bytes duplicate_names() {
  return testing::write_zip({{"poses.npy", testing::patterned(64, 3), false},
                             {"poses.npy", testing::patterned(64, 7), false}})
      .bytes;
}

Bytes claims_3_gib() {
  testing::ZipLayout z = testing::write_zip({{"a.npy", Bytes(4000, 0), true}});
  testing::set_le(&z.bytes, z.central_offsets[0] + 24, 0xC0000000u, 4);
  return z.bytes;
}

Bytes bad_crc() {
  testing::ZipLayout z = testing::write_zip({{"a.npy", testing::patterned(4000, 5), true}});
  z.bytes[z.central_offsets[0] + 16] ^= 1;
  return z.bytes;
}

void print_outcome(const char* reader, const Outcome& o) {
  std::printf("  %-7s %s, %d members read, %llu bytes out%s%s\n", reader,
              o.opened ? "opened" : "refused", o.members_read,
              static_cast<unsigned long long>(o.bytes_out),
              o.error.empty() ? "" : "; error: ", o.error.c_str());
}

}  // namespace
}  // namespace t2mx::exporter

int main() {
  using namespace t2mx::exporter;
  std::printf("zip readers on the same bytes (libzip %s, zlib %s)\n", zip_libzip_version(),
              zlibVersion());
  for (NpzCompression c : {NpzCompression::kStored, NpzCompression::kDeflate}) {
    const Bytes npz = motion_npz(c);
    const double ours = median_ms([&] { read_with_ours(npz); });
    const double theirs = median_ms([&] { read_with_libzip(npz); });
    std::printf("%s npz, %zu bytes: ours %.3f ms, libzip %.3f ms (median of 15)\n",
                c == NpzCompression::kStored ? "stored  " : "deflated", npz.size(), ours, theirs);
  }
  const std::pair<const char*, Bytes> attacks[] = {
      {"one deflate stream named by 50 entries (2 MiB each)", shared_stream_bomb()},
      {"two members named poses.npy", duplicate_names()},
      {"a member claiming 3 GiB from 4000 zeros", claims_3_gib()},
      {"a deflated member with a wrong CRC-32", bad_crc()},
  };
  for (const auto& [what, bytes] : attacks) {
    std::printf("%s (%zu bytes):\n", what, bytes.size());
    print_outcome("ours", read_with_ours(bytes));
    print_outcome("libzip", read_with_libzip(bytes));
  }
  return 0;
}
