// html_unescape: Python's html.unescape (the function CLIP's basic_clean calls twice) over code
// points, into a caller buffer. Numeric references follow the HTML5 rules Python implements
// (Windows-1252 for 0x80..0x9F, U+FFFD for NUL, surrogates and values past U+10FFFF, nothing
// for the other forbidden code points); named references use the WHATWG table, including the
// legacy names that need no ';' and the longest-prefix rule for them ("&notit;" is "¬it;").
#pragma once

#include <cstdint>

namespace t2mx {
namespace text {

struct HtmlUnescapeResult {
  int32_t code_points = 0;   // written to the output
  bool output_full = false;  // the output could not hold all of it; what fits was written
};

// Unescapes `in` (`size` code points) into `out` (room for `capacity`). `out` must not overlap
// `in`. The output is never longer than the input, so capacity >= size always suffices.
HtmlUnescapeResult html_unescape(const int32_t* in, int32_t size, int32_t* out, int32_t capacity);

}  // namespace text
}  // namespace t2mx
