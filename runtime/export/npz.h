// NumPy's .npz format: a zip archive of .npy arrays (np.savez stores them,
// np.savez_compressed deflates them). The reader opens the zip with
// runtime/export/zip_archive.h (zip64 records included, as numpy writes them; deflated
// entries inflated with zlib; every CRC-32 checked; its ZipLimits apply) and hands back each
// array in C order. A reader names the keys it needs (NpzReadOptions::keys): only those members
// are inflated and parsed, the others cost nothing (a 1 MB file with a 1 GB member nobody
// reads stays 1 MB). Entries of Python objects (dtype '|O', which would need unpickling) are
// skipped with a note in `skipped` (skip_reason() gives it per key, so a reader can say why a
// key it needs is absent); anything else that is malformed is an error naming the entry and
// the field at fault.
//
// Host-tool and loader code: the archive owns its arrays; reading allocates.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "runtime/core/result.h"
#include "runtime/export/npy.h"
#include "runtime/export/zip_archive.h"

namespace t2mx::exporter {

struct NpzEntry {
  std::string name;  // the key, without the ".npy" suffix numpy adds inside the zip
  NpyArray array;
};

struct NpzArchive {
  std::vector<NpzEntry> entries;  // in archive order
  // One line per entry that was not read, saying why (e.g. "joint2num: dtype object,
  // needs pickle; skipped").
  std::vector<std::string> skipped;
  // Keys in the archive that the reader did not ask for (NpzReadOptions::keys): never inflated.
  std::vector<std::string> not_read;

  // The array called `name`, or nullptr. The pointer lives as long as the archive
  // and until entries are next changed.
  const NpyArray* find(const std::string& name) const;
  // Why key `name` is in the archive but was not read (its `skipped` note after "name: "),
  // or nullptr when it was read, not asked for, or is not there.
  const std::string* skip_reason(const std::string& name) const;
  // Adds or replaces the entry `name`.
  void set(const std::string& name, NpyArray array);
};

enum class NpzCompression {
  kStored,   // as np.savez
  kDeflate,  // as np.savez_compressed
};

struct NpzReadOptions {
  // The keys (without ".npy") to read; empty reads every member. Keys that are not in the
  // archive are simply absent from the result.
  std::vector<std::string> keys;
  ZipLimits limits;
};

// Parses the .npz held in `bytes` (the members `options` asks for). `what` names the archive
// in messages.
// Errors (kInvalidFile): no end-of-central-directory record (truncated or not a zip),
// central directory or local header out of bounds or with a bad signature, multi-disk
// archives, encrypted entries, a compression method other than stored/deflate
// (kUnsupportedVersion), inflate failures, size or CRC-32 mismatches; plus every
// parse_npy error, prefixed with the archive and entry name.
Result<NpzArchive> parse_npz(const std::uint8_t* bytes, std::size_t size, const char* what,
                             const NpzReadOptions& options = {});

// Serialises `archive` as a zip of "<name>.npy" members that numpy's np.load reads.
// Timestamps are fixed (1980-01-01 00:00) so the same arrays give the same bytes.
// Errors: kInvalidArgument for an empty or duplicate name or an array serialize_npy
// refuses; kOutOfRange when the archive would need zip64 (over 4 GiB).
Result<std::vector<std::uint8_t>> serialize_npz(const NpzArchive& archive,
                                                NpzCompression compression);

Result<NpzArchive> read_npz_file(const char* path, const NpzReadOptions& options = {});
Status write_npz_file(const char* path, const NpzArchive& archive, NpzCompression compression);

}  // namespace t2mx::exporter
