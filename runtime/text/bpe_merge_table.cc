// The hash is Fibonacci hashing of the packed pair with linear probing at most half full, so a
// lookup is one or two cache lines. apply_bpe keeps each adjacent pair's rank and, after a merge
// step, looks up only the pairs that touch a merged symbol.
#include "runtime/text/bpe_merge_table.h"

namespace t2mx {
namespace text {
namespace {

uint64_t pack(int32_t left, int32_t right) {
  return (static_cast<uint64_t>(static_cast<uint32_t>(left)) << 32) | static_cast<uint32_t>(right);
}

}  // namespace

BpeMergeTable::BpeMergeTable(int32_t merge_count) {
  size_t capacity = 16;
  while (capacity < 2 * static_cast<size_t>(merge_count > 0 ? merge_count : 0)) capacity *= 2;
  slots_.assign(capacity, Slot{kEmpty, Merge{}});
  mask_ = capacity - 1;
}

size_t BpeMergeTable::slot_of(uint64_t key) const {
  size_t slot = static_cast<size_t>((key * 0x9E3779B97F4A7C15ull) >> 20) & mask_;
  while (slots_[slot].key != kEmpty && slots_[slot].key != key) slot = (slot + 1) & mask_;
  return slot;
}

void BpeMergeTable::insert(int32_t left, int32_t right, Merge merge) {
  const uint64_t key = pack(left, right);
  Slot& slot = slots_[slot_of(key)];
  slot.key = key;
  slot.merge = merge;
}

BpeMergeTable::Merge BpeMergeTable::find(int32_t left, int32_t right) const {
  if (slots_.empty()) return Merge{};
  const Slot& slot = slots_[slot_of(pack(left, right))];
  return slot.key == kEmpty ? Merge{} : slot.merge;
}

int32_t apply_bpe(const BpeMergeTable& table, int32_t* symbols, int32_t* pair_ranks, int32_t size) {
  if (size < 2) return size;
  for (int32_t i = 0; i + 1 < size; ++i)
    pair_ranks[i] = table.find(symbols[i], symbols[i + 1]).rank;
  for (;;) {
    int32_t best = 0;
    for (int32_t i = 1; i + 1 < size; ++i) {
      if (pair_ranks[i] < pair_ranks[best]) best = i;
    }
    if (pair_ranks[best] == kNoMerge) break;
    const int32_t first = symbols[best];
    const int32_t second = symbols[best + 1];
    const int32_t merged = table.find(first, second).merged_id;
    // One pass, compacting in place: the output index never passes the input index, so
    // symbols[i], symbols[i + 1] and pair_ranks[i] are read before anything overwrites them.
    int32_t out = 0;
    int32_t previous_source = -1;
    bool previous_merged = false;
    int32_t i = 0;
    while (i < size) {
      const bool merge_here = i + 1 < size && symbols[i] == first && symbols[i + 1] == second;
      const int32_t symbol = merge_here ? merged : symbols[i];
      if (out > 0) {
        // An untouched pair keeps its rank; a pair with a new symbol in it is looked up.
        pair_ranks[out - 1] = (!merge_here && !previous_merged)
                                  ? pair_ranks[previous_source]
                                  : table.find(symbols[out - 1], symbol).rank;
      }
      previous_source = i;
      previous_merged = merge_here;
      symbols[out++] = symbol;
      i += merge_here ? 2 : 1;
    }
    size = out;
    if (size < 2) break;
  }
  return size;
}

}  // namespace text
}  // namespace t2mx
