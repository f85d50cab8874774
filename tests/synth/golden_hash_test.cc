// The benchmark's bytes are pinned: a small synthetic set per subset, written by the synth
// writer for a fixed seed and count, must hash to the committed golden value. Any change to the
// generated motion, captions, labels or the packed layout changes a hash, so it has to be made
// deliberately (update the table with the value the failure prints). The suite also runs in the
// clang-14 preset (host-clang-synth), so GCC and Clang are proven to build the same benchmark:
// C++ leaves the order of a call's arguments unspecified, and two random draws in one call once
// made the compilers disagree.
#include <gtest/gtest.h>

#include <cinttypes>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>

#include "tests/support/scratch_files.h"
#include "training/data/synth/synth_dataset_writer.h"

namespace t2mx::synth {
namespace {

// FNV-1a, 64 bits: tiny, and plenty to notice that bytes changed.
std::uint64_t fnv1a64(const std::string& bytes) {
  std::uint64_t hash = 0xcbf29ce484222325ull;
  for (unsigned char c : bytes) {
    hash ^= c;
    hash *= 0x100000001b3ull;
  }
  return hash;
}

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

struct GoldenSet {
  SynthSubset subset;
  std::uint64_t packed_hash;  // of the .t2mxdata file
  std::uint64_t labels_hash;  // of its .labels.jsonl
};

// Seed 2024, 6 sequences of one subset each (stand-in design skeleton, degraded lq subset). The
// values are what GCC 12 wrote before the draws were sequenced (the fix kept GCC's order).
constexpr std::uint64_t kSeed = 2024;
constexpr int kCount = 6;
const GoldenSet kGolden[] = {
    {SynthSubset::kBodyHighQuality, 0xb566b9740605fb55ull, 0xc3d3a44d30bb47c9ull},
    {SynthSubset::kFaceOnly, 0xce50fa43101f245dull, 0xe84d0c634825e4b5ull},
    {SynthSubset::kBodyHandHighQuality, 0xe5301bf8045a084full, 0x562ea728a119bb56ull},
    {SynthSubset::kWholeBodyLowerQuality, 0xd579ea5516f3ef31ull, 0x1be06522812c6ce0ull},
};

TEST(SynthGoldenHash, SmallSetOfEverySubsetHasTheCommittedBytes) {
  for (const GoldenSet& golden : kGolden) {
    const char* name = subset_spec(golden.subset).name;
    SCOPED_TRACE(name);
    SynthOptions options;
    options.seed = kSeed;
    options.subsets = {golden.subset};
    SynthWriteOptions write;
    write.count = kCount;
    write.threads = 2;
    write.path = test_support::scratch_path(std::string(name) + ".t2mxdata");
    const Status status = write_synth_dataset(options, write);
    ASSERT_TRUE(status.is_ok()) << status.message();
    const std::string packed = read_all(write.path);
    const std::string labels = read_all(write.path + ".labels.jsonl");
    ASSERT_GT(packed.size(), 1000u);
    ASSERT_GT(labels.size(), 100u);
    EXPECT_EQ(fnv1a64(packed), golden.packed_hash)
        << "packed bytes of " << name << " changed: 0x" << std::hex << fnv1a64(packed);
    EXPECT_EQ(fnv1a64(labels), golden.labels_hash)
        << "labels of " << name << " changed: 0x" << std::hex << fnv1a64(labels);
  }
}

}  // namespace
}  // namespace t2mx::synth
