// Label combinations (label_combinations.h).
#include "training/data/preprocess/label_combinations.h"

#include <algorithm>
#include <set>

namespace t2mx::data {
namespace {

// FNV-1a then a splitmix64 finaliser: stable across platforms and runs, unlike std::hash.
std::uint64_t hash_text(std::string_view text, std::uint64_t seed) {
  std::uint64_t h = 1469598103934665603ull ^ seed;
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  h ^= h >> 30;
  h *= 0xBF58476D1CE4E5B9ull;
  h ^= h >> 27;
  h *= 0x94D049BB133111EBull;
  return h ^ (h >> 31);
}

}  // namespace

std::string_view label_class(std::string_view label) {
  return label.substr(0, label.find(':'));
}

std::vector<std::string> label_combinations(const std::vector<TrackLabel>& labels) {
  if (labels.empty()) return {};
  std::set<std::string> names[3];
  for (const TrackLabel& l : labels) {
    names[static_cast<int>(l.track)].insert(std::string(label_class(l.label)));
  }
  for (std::set<std::string>& n : names)
    if (n.empty()) n.insert("-");
  std::vector<std::string> out;
  for (const std::string& action : names[0])
    for (const std::string& gesture : names[1])
      for (const std::string& expression : names[2])
        out.push_back(action + "|" + gesture + "|" + expression);
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::string> label_combinations(const std::vector<LabelSpan>& labels) {
  std::vector<TrackLabel> views;
  views.reserve(labels.size());
  for (const LabelSpan& l : labels) views.push_back({l.track, l.label});
  return label_combinations(views);
}

bool combination_held_out(std::string_view combination, std::uint64_t seed, double share) {
  const double unit =
      static_cast<double>(hash_text(combination, seed) >> 11) * (1.0 / 9007199254740992.0);
  return unit < share;
}

}  // namespace t2mx::data
