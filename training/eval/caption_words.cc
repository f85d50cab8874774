// Captions as words (caption_words.h).
#include "training/eval/caption_words.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

namespace t2mx::eval {

std::vector<std::string> caption_words(std::string_view caption) {
  std::vector<std::string> words;
  std::string word;
  for (const char c : caption) {
    if ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z')) {
      word += static_cast<char>(c | 0x20);
    } else if (!word.empty()) {
      words.push_back(std::move(word));
      word.clear();
    }
  }
  if (!word.empty()) words.push_back(std::move(word));
  return words;
}

WordVocabulary WordVocabulary::build(const std::vector<std::string>& captions, int min_count) {
  std::map<std::string, int> counts;
  for (const std::string& c : captions)
    for (std::string& w : caption_words(c)) ++counts[std::move(w)];
  std::vector<std::string> words;
  for (const auto& [word, count] : counts)
    if (count >= min_count) words.push_back(word);
  return from_words(words);
}

WordVocabulary WordVocabulary::from_words(const std::vector<std::string>& words) {
  WordVocabulary v;
  v.words_ = words;
  std::sort(v.words_.begin(), v.words_.end());
  v.words_.erase(std::unique(v.words_.begin(), v.words_.end()), v.words_.end());
  for (std::size_t i = 0; i < v.words_.size(); ++i) v.index_[v.words_[i]] = static_cast<int>(i) + 2;
  return v;
}

int WordVocabulary::id(std::string_view word) const {
  const auto it = index_.find(std::string(word));
  return it == index_.end() ? kUnknown : it->second;
}

std::vector<int> WordVocabulary::ids(std::string_view caption) const {
  std::vector<int> out;
  for (const std::string& w : caption_words(caption)) out.push_back(id(w));
  if (out.empty()) out.push_back(kUnknown);
  return out;
}

CaptionRetrieval::CaptionRetrieval(const std::vector<std::string>& captions)
    : vocabulary_(WordVocabulary::build(captions)) {
  std::vector<int> document_frequency(static_cast<std::size_t>(vocabulary_.size()), 0);
  for (const std::string& c : captions) {
    const std::vector<int> ids = vocabulary_.ids(c);
    for (const int id : std::set<int>(ids.begin(), ids.end())) ++document_frequency[id];
  }
  idf_.assign(document_frequency.size(), 0.0);
  const double n = static_cast<double>(std::max<std::size_t>(captions.size(), 1));
  for (std::size_t i = 2; i < idf_.size(); ++i)
    if (document_frequency[i] > 0) idf_[i] = std::log(n / document_frequency[i]) + 1.0;
  indexed_.reserve(captions.size());
  for (const std::string& c : captions) indexed_.push_back(vectorise(c));
}

CaptionRetrieval::SparseVector CaptionRetrieval::vectorise(std::string_view caption) const {
  std::map<int, double> weights;
  for (const int id : vocabulary_.ids(caption))
    if (id >= 2) weights[id] += idf_[static_cast<std::size_t>(id)];
  double norm = 0.0;
  for (const auto& [id, w] : weights) norm += w * w;
  norm = std::sqrt(norm);
  SparseVector out;
  for (const auto& [id, w] : weights) out.emplace_back(id, norm > 0.0 ? w / norm : 0.0);
  return out;
}

int CaptionRetrieval::nearest(std::string_view caption) const {
  const SparseVector query = vectorise(caption);
  int best = -1;
  double best_score = -1.0;
  for (std::size_t i = 0; i < indexed_.size(); ++i) {
    double score = 0.0;
    auto a = query.begin();
    for (const auto& [id, w] : indexed_[i]) {
      while (a != query.end() && a->first < id) ++a;
      if (a != query.end() && a->first == id) score += a->second * w;
    }
    if (score > best_score) {
      best_score = score;
      best = static_cast<int>(i);
    }
  }
  return best;
}

}  // namespace t2mx::eval
