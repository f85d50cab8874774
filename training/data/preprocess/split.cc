// Seeded 80/10/10 split (see split.h).
#include "training/data/preprocess/split.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "training/data/preprocess/mirror_sample.h"

namespace t2mx::data {
namespace {

// FNV-1a of the id, mixed with the seed by splitmix64's finaliser.
std::uint64_t split_key(const std::string& id, std::uint64_t seed) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : id) {
    h ^= c;
    h *= 1099511628211ull;
  }
  std::uint64_t z = h ^ (seed + 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

}  // namespace

std::vector<Split> assign_splits(const std::vector<std::string>& ids,
                                 const std::vector<Split>& given, std::uint64_t seed,
                                 SplitFractions fractions) {
  std::vector<Split> out(ids.size(), Split::kUnassigned);
  // A group takes a given split if any member has one.
  std::map<std::string, Split> group_split;
  for (size_t i = 0; i < ids.size(); ++i) {
    const Split s = i < given.size() ? given[i] : Split::kUnassigned;
    Split& g = group_split[unmirrored_id(ids[i])];
    if (s != Split::kUnassigned) g = s;
  }
  std::vector<std::pair<std::uint64_t, std::string>> open;
  for (const auto& [id, split] : group_split) {
    if (split == Split::kUnassigned) open.emplace_back(split_key(id, seed), id);
  }
  std::sort(open.begin(), open.end());
  const size_t n = open.size();
  const size_t train = static_cast<size_t>(std::llround(fractions.train * n));
  const size_t val =
      std::min(n - std::min(n, train), static_cast<size_t>(std::llround(fractions.val * n)));
  for (size_t k = 0; k < n; ++k) {
    group_split[open[k].second] = k < train         ? Split::kTrain
                                  : k < train + val ? Split::kVal
                                                    : Split::kTest;
  }
  for (size_t i = 0; i < ids.size(); ++i) out[i] = group_split[unmirrored_id(ids[i])];
  return out;
}

}  // namespace t2mx::data
