// The 80/10/10 train/val/test split (paper §5), reproducible from a seed. Samples that already
// have a split (HumanML3D's official lists) keep it. The others are grouped by
// unmirrored_id (a motion and its mirror never land in different splits), each group gets the
// key hash(seed, id), groups are sorted by key, and the first 80 % (rounded) are train, the next
// 10 % val, the rest test. The result depends only on the seed and the set of ids, not on the
// order of the samples.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "training/data/motion_sample.h"

namespace t2mx::data {

struct SplitFractions {
  double train = 0.8;
  double val = 0.1;
};

// Splits for `ids` (one per sample; `given[i]` != kUnassigned is kept). Returns one split per id.
std::vector<Split> assign_splits(const std::vector<std::string>& ids,
                                 const std::vector<Split>& given, std::uint64_t seed,
                                 SplitFractions fractions = {});

}  // namespace t2mx::data
