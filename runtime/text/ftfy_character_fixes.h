// The character-level repairs of ftfy.fix_text (ftfy 6's defaults) that need no guessing, as
// CLIP's basic_clean gets them: terminal escapes removed, C1 controls read as Windows-1252,
// Latin ligatures split, fullwidth and halfwidth forms made normal width, curly quotes made
// straight, and invisible control characters removed. What ftfy does by heuristics (mojibake
// repair, the "is this HTML?" guess) is not done; see runtime/text/README.md.
#pragma once

#include <cstdint>

#include "runtime/text/clip_text_cleaning.h"

namespace t2mx {
namespace text {

// Applies the fixes above, in ftfy's order, from `in` to `out` (must not overlap; room for
// `capacity`). A code point grows into at most 3 (ﬃ -> ffi), but only code points of 3 UTF-8
// bytes do, so an output of as many code points as the text had bytes always suffices.
CleaningResult apply_ftfy_character_fixes(const int32_t* in, int32_t size, int32_t* out,
                                          int32_t capacity);

}  // namespace text
}  // namespace t2mx
