// The text clean-up CLIP's tokenizer does before splitting, over code points in caller buffers
// (no heap): NFC, white-space clean-up and Python's str.lower(). html_unescape.h has the HTML
// step, ftfy_character_fixes.h ftfy's table-driven repairs; ftfy's mojibake repair is not done
// (runtime/text/README.md).
#pragma once

#include <cstdint>

namespace t2mx {
namespace text {

// Canonical decomposition never makes more than this many code points from one (checked over
// every code point by the tests), so an NFC output buffer of 4 x the input always suffices.
inline constexpr int32_t kMaxCanonicalExpansion = 4;

struct CleaningResult {
  int32_t code_points = 0;   // written to the output
  bool output_full = false;  // the output could not hold all of it; a prefix was written
};

// NFC of `in` into `out` (must not overlap; room for `capacity`): canonical decomposition per
// code point (utf8proc_decompose_char), canonical ordering of combining marks, then
// utf8proc_normalize_utf32's composition in place. With capacity < kMaxCanonicalExpansion *
// size the input is shortened until its decomposition fits (output_full tells).
CleaningResult normalize_nfc(const int32_t* in, int32_t size, int32_t* out, int32_t capacity);

// CLIP's whitespace_clean, in place: every run of white space (regex \s) becomes one U+0020 and
// the ends are stripped. Returns the new length.
int32_t collapse_white_space(int32_t* text, int32_t size);

// Python's str.lower(): the full lower-case mapping (U+0130 becomes "i" + U+0307, all else maps
// one to one through utf8proc_tolower) and the Final_Sigma rule for U+03A3. `out` must not
// overlap `in`; the output is at most one code point longer per U+0130.
CleaningResult python_lower(const int32_t* in, int32_t size, int32_t* out, int32_t capacity);

}  // namespace text
}  // namespace t2mx
