// Captions as words, for the evaluator's own text encoder (motion_text_extractor.h: word
// embeddings learned on the train split, not the generator's CLIP encoder) and for the
// memorisation baseline that answers a test caption with the train motion of the most similar
// train caption (TF-IDF cosine over words).
//
// Words are maximal runs of ASCII letters, lower-cased ("A man waves his LEFT hand." -> a, man,
// waves, his, left, hand); everything else separates words. Torch-free.
#pragma once

#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace t2mx::eval {

std::vector<std::string> caption_words(std::string_view caption);

// Word ids: 0 is padding, 1 an unknown word, then the known words in sorted order.
class WordVocabulary {
 public:
  static constexpr int kPadding = 0;
  static constexpr int kUnknown = 1;

  WordVocabulary() = default;
  // Every word occurring at least `min_count` times in `captions`.
  static WordVocabulary build(const std::vector<std::string>& captions, int min_count = 1);
  // From words() of another vocabulary (a checkpoint's note), one word a line.
  static WordVocabulary from_words(const std::vector<std::string>& words);

  int size() const { return static_cast<int>(words_.size()) + 2; }
  int id(std::string_view word) const;
  std::vector<int> ids(std::string_view caption) const;  // at least one id (kUnknown if empty)
  const std::vector<std::string>& words() const { return words_; }

 private:
  std::vector<std::string> words_;
  std::unordered_map<std::string, int> index_;
};

// Nearest caption by TF-IDF cosine (idf = log(N / df) + 1 over the indexed captions; ties go to
// the lower index, so retrieval is deterministic).
class CaptionRetrieval {
 public:
  explicit CaptionRetrieval(const std::vector<std::string>& captions);
  // Index of the indexed caption most similar to `caption`; -1 when nothing was indexed.
  int nearest(std::string_view caption) const;

 private:
  using SparseVector = std::vector<std::pair<int, double>>;  // (word id, weight), by id, unit norm
  SparseVector vectorise(std::string_view caption) const;

  WordVocabulary vocabulary_;
  std::vector<double> idf_;  // by word id
  std::vector<SparseVector> indexed_;
};

}  // namespace t2mx::eval
