// The hand-written form of CLIP's word pattern. Case-insensitive matching of the ASCII
// alternatives only has to know U+017F LATIN SMALL LETTER LONG S, the one lower-case code point
// that simple case folding maps onto a letter of them ("s"); the text is already lower case.
#include "runtime/text/clip_pre_tokenizer.h"

#include "runtime/text/unicode_classes.h"

namespace t2mx {
namespace text {
namespace {

bool equals_ignoring_case(int32_t c, char ascii) {
  if (c == ascii) return true;
  if (ascii >= 'a' && ascii <= 'z' && c == ascii - 'a' + 'A') return true;
  return ascii == 's' && c == 0x17F;
}

}  // namespace

int32_t ClipPreTokenizer::match_literal(int32_t at, const char* pattern) const {
  int32_t i = 0;
  for (; pattern[i] != '\0'; ++i) {
    if (at + i >= size_ || !equals_ignoring_case(text_[at + i], pattern[i])) return 0;
  }
  return i;
}

bool ClipPreTokenizer::next(Piece* piece) {
  static const char* const kContractions[] = {"'s", "'t", "'re", "'ve", "'m", "'ll", "'d"};
  while (position_ < size_) {
    const int32_t at = position_;
    const int32_t c = text_[at];
    piece->begin = at;
    piece->kind = PieceKind::kWord;
    if (c == '<') {
      if (int32_t n = match_literal(at, "<|startoftext|>")) {
        piece->kind = PieceKind::kStartOfText;
        piece->end = position_ = at + n;
        return true;
      }
      if (int32_t n = match_literal(at, "<|endoftext|>")) {
        piece->kind = PieceKind::kEndOfText;
        piece->end = position_ = at + n;
        return true;
      }
    }
    if (c == '\'') {
      for (const char* contraction : kContractions) {
        if (int32_t n = match_literal(at, contraction)) {
          piece->end = position_ = at + n;
          return true;
        }
      }
    }
    const SplitClass cls = split_class(c);
    if (cls == SplitClass::kSpace || cls == SplitClass::kUnmatched) {
      ++position_;
      continue;
    }
    int32_t end = at + 1;
    if (cls == SplitClass::kLetter || cls == SplitClass::kOther) {
      // [\p{L}]+ and [^\s\p{L}\p{N}]+ are greedy runs of their own class.
      while (end < size_ && split_class(text_[end]) == cls) ++end;
    }  // [\p{N}] takes one code point
    piece->end = position_ = end;
    return true;
  }
  return false;
}

}  // namespace text
}  // namespace t2mx
