// NFC, white space and lower case as CLIP's Python tokenizer sees them. utf8proc_map and
// utf8proc_NFC allocate, so NFC is put together from the per-code-point parts instead.
#include "runtime/text/clip_text_cleaning.h"

#include <utf8proc.h>

#include "runtime/text/unicode_classes.h"

namespace t2mx {
namespace text {
namespace {

int32_t combining_class(int32_t c) {
  return c < 0x300 ? 0 : utf8proc_get_property(c)->combining_class;
}

// Stable sort of each run of non-starters by combining class (Unicode's canonical ordering),
// by insertion: runs are short in any real text.
void canonical_order(int32_t* text, int32_t size) {
  for (int32_t i = 1; i < size; ++i) {
    const int32_t c = text[i];
    const int32_t cc = combining_class(c);
    if (cc == 0) continue;
    int32_t j = i;
    while (j > 0) {
      const int32_t prev_cc = combining_class(text[j - 1]);
      if (prev_cc <= cc) break;  // also stops at a starter (class 0)
      text[j] = text[j - 1];
      --j;
    }
    text[j] = c;
  }
}

constexpr int32_t kCapitalSigma = 0x3A3;
constexpr int32_t kSmallSigma = 0x3C3;
constexpr int32_t kFinalSigma = 0x3C2;

// Python's rule (Objects/unicodeobject.c, handle_capital_sigma): Σ is final when a cased letter
// precedes it and none follows it, skipping case-ignorable code points on both sides.
bool is_final_sigma(const int32_t* text, int32_t size, int32_t at) {
  int32_t j = at - 1;
  while (j >= 0 && is_case_ignorable(text[j])) --j;
  if (j < 0 || !is_cased(text[j])) return false;
  j = at + 1;
  while (j < size && is_case_ignorable(text[j])) ++j;
  return j == size || !is_cased(text[j]);
}

}  // namespace

CleaningResult normalize_nfc(const int32_t* in, int32_t size, int32_t* out, int32_t capacity) {
  CleaningResult result;
  int32_t length = 0;
  for (int32_t i = 0; i < size; ++i) {
    int boundclass = UTF8PROC_BOUNDCLASS_START;
    const utf8proc_ssize_t room = capacity - length;
    const utf8proc_ssize_t n =
        utf8proc_decompose_char(in[i], out + length, room, UTF8PROC_DECOMPOSE, &boundclass);
    if (n < 0 || n > room) {  // did not fit (or, impossibly, an error): stop before it
      result.output_full = true;
      break;
    }
    length += static_cast<int32_t>(n);
  }
  canonical_order(out, length);
  const utf8proc_ssize_t composed =
      utf8proc_normalize_utf32(out, length, static_cast<utf8proc_option_t>(UTF8PROC_COMPOSE));
  result.code_points = composed < 0 ? length : static_cast<int32_t>(composed);
  return result;
}

int32_t collapse_white_space(int32_t* text, int32_t size) {
  int32_t length = 0;
  bool pending_space = false;
  for (int32_t i = 0; i < size; ++i) {
    if (is_white_space(text[i])) {
      pending_space = length > 0;  // leading white space is dropped
      continue;
    }
    if (pending_space) text[length++] = ' ';
    pending_space = false;
    text[length++] = text[i];
  }
  return length;  // trailing white space was never written
}

CleaningResult python_lower(const int32_t* in, int32_t size, int32_t* out, int32_t capacity) {
  CleaningResult result;
  int32_t length = 0;
  for (int32_t i = 0; i < size; ++i) {
    const int32_t c = in[i];
    if (c == 0x130) {  // LATIN CAPITAL LETTER I WITH DOT ABOVE: SpecialCasing's one 1:2 mapping
      if (length + 2 > capacity) {
        result.output_full = true;
        break;
      }
      out[length++] = 'i';
      out[length++] = 0x307;
      continue;
    }
    if (length == capacity) {
      result.output_full = true;
      break;
    }
    if (c < 0x80) {
      out[length++] = (c >= 'A' && c <= 'Z') ? c + ('a' - 'A') : c;
    } else if (c == kCapitalSigma) {
      out[length++] = is_final_sigma(in, size, i) ? kFinalSigma : kSmallSigma;
    } else {
      out[length++] = utf8proc_tolower(c);
    }
  }
  result.code_points = length;
  return result;
}

}  // namespace text
}  // namespace t2mx
