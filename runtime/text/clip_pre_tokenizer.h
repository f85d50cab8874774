// ClipPreTokenizer: CLIP's split of cleaned, lower-cased text into words, i.e. re.findall of
//   <\|startoftext\|>|<\|endoftext\|>|'s|'t|'re|'ve|'m|'ll|'d|[\p{L}]+|[\p{N}]|[^\s\p{L}\p{N}]+
// with the `regex` module and IGNORECASE, written out by hand over code points (no regex
// engine, no heap). Alternatives are tried in that order at each position; a position that
// none matches (white space, U+0345) is skipped.
#pragma once

#include <cstdint>

namespace t2mx {
namespace text {

enum class PieceKind : uint8_t {
  kWord,         // text for byte-pair encoding
  kStartOfText,  // the literal "<|startoftext|>": CLIP maps it straight to its special id
  kEndOfText,    // the literal "<|endoftext|>"
};

struct Piece {
  int32_t begin = 0;  // code point offsets into the text, [begin, end)
  int32_t end = 0;
  PieceKind kind = PieceKind::kWord;
};

// Walks the pieces of a text it borrows (the text must outlive it and stay unchanged).
class ClipPreTokenizer {
 public:
  ClipPreTokenizer(const int32_t* text, int32_t size) : text_(text), size_(size) {}
  // The next piece, or false when the text is used up.
  bool next(Piece* piece);

 private:
  // Length of the ASCII literal `pattern` matched at `at` under IGNORECASE (0: no match).
  int32_t match_literal(int32_t at, const char* pattern) const;

  const int32_t* text_;
  int32_t size_;
  int32_t position_ = 0;
};

}  // namespace text
}  // namespace t2mx
