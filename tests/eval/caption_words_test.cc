// Captions as words: the evaluator's vocabulary and the nearest-train-caption baseline.
#include "training/eval/caption_words.h"

#include <gtest/gtest.h>

namespace t2mx::eval {
namespace {

TEST(CaptionWords, LowerCasedLetterRunsAnythingElseSeparates) {
  EXPECT_EQ(
      caption_words("A man waves his LEFT hand, then-smiles!"),
      (std::vector<std::string>{"a", "man", "waves", "his", "left", "hand", "then", "smiles"}));
  EXPECT_TRUE(caption_words(" 42 ... ").empty());
}

TEST(WordVocabulary, KnownWordsGetStableIdsUnknownAndEmptyCaptionsGetTheUnknownId) {
  const WordVocabulary v = WordVocabulary::build({"a person walks", "a person jumps", "walks"}, 2);
  EXPECT_EQ(v.words(), (std::vector<std::string>{"a", "person", "walks"}));  // jumps: once
  EXPECT_EQ(v.size(), 5);
  EXPECT_EQ(v.ids("A person jumps"), (std::vector<int>{2, 3, WordVocabulary::kUnknown}));
  EXPECT_EQ(v.ids("..."), (std::vector<int>{WordVocabulary::kUnknown}));
  const WordVocabulary copy = WordVocabulary::from_words(v.words());
  EXPECT_EQ(copy.ids("walks a person"), v.ids("walks a person"));
}

TEST(CaptionRetrieval, FindsTheCaptionSharingTheRarestWords) {
  const CaptionRetrieval retrieval({"a person walks forward", "a person waves the left hand",
                                    "a person waves the right hand and smiles", "a person jumps"});
  EXPECT_EQ(retrieval.nearest("someone waves with the right hand"), 2);
  EXPECT_EQ(retrieval.nearest("A person jumps."), 3);
  // "person" is in every caption (low idf); "walks" decides.
  EXPECT_EQ(retrieval.nearest("the person walks"), 0);
  // Nothing in common: the first caption, deterministically.
  EXPECT_EQ(retrieval.nearest("zzz"), 0);
  EXPECT_EQ(CaptionRetrieval({}).nearest("a person"), -1);
}

}  // namespace
}  // namespace t2mx::eval
