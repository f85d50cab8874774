// BpeMergeTable: (left symbol id, right symbol id) -> (rank, merged id), an open-addressing
// hash built once from the merge list, and the byte-pair encoding of one word over it.
// Lookups and apply_bpe never allocate.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace t2mx {
namespace text {

inline constexpr int32_t kNoMerge = INT32_MAX;  // rank of a pair that is not in the list

class BpeMergeTable {
 public:
  struct Merge {
    int32_t rank = kNoMerge;  // position in the merge list; lower merges first
    int32_t merged_id = -1;
  };

  BpeMergeTable() = default;
  // Room for `merge_count` pairs (allocates once).
  explicit BpeMergeTable(int32_t merge_count);

  // Adds or replaces a pair; a pair listed twice keeps its later rank, as Python's dict does.
  void insert(int32_t left, int32_t right, Merge merge);
  Merge find(int32_t left, int32_t right) const;

 private:
  struct Slot {
    uint64_t key;  // kEmpty or (left << 32 | right)
    Merge merge;
  };
  static constexpr uint64_t kEmpty = ~uint64_t{0};
  std::size_t slot_of(uint64_t key) const;

  std::vector<Slot> slots_;
  uint64_t mask_ = 0;
};

// CLIP's bpe(): while some adjacent pair is in the table, takes the pair of lowest rank and
// merges every occurrence of it, left to right without overlap. Works in place on `symbols`
// (`size` ids) with `pair_ranks` as scratch of the same size; returns the new length.
int32_t apply_bpe(const BpeMergeTable& table, int32_t* symbols, int32_t* pair_ranks, int32_t size);

}  // namespace text
}  // namespace t2mx
