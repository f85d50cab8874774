// The character classes CLIP's tokenizer relies on, as Python defines them, answered from
// utf8proc's Unicode 15 tables: the `regex` module's \s, \p{L} and \p{N} (for CLIP's split) and
// the Cased / Case_Ignorable properties that str.lower() consults for the final sigma.
//
// Checked against Python 3.11 and regex 2026.5 over every code point: the answers agree except
// for code points that utf8proc 2.8 (Unicode 15.0) does not yet assign; those count as "other".
#pragma once

#include <cstdint>

namespace t2mx {
namespace text {

enum class SplitClass : uint8_t {
  kSpace,   // \s: the White_Space property
  kLetter,  // \p{L}: Lu Ll Lt Lm Lo
  kNumber,  // \p{N}: Nd Nl No
  kOther,   // [^\s\p{L}\p{N}]
  // Matches none of CLIP's alternatives, so the pattern skips it like white space. Only
  // U+0345 COMBINING GREEK YPOGEGRAMMENI: under IGNORECASE it folds to a letter (U+03B9), so
  // the negated class refuses it while [\p{L}] still does not take it.
  kUnmatched,
};

SplitClass split_class(int32_t code_point);

// Python's \s for str patterns in the `regex` module (the White_Space property).
bool is_white_space(int32_t code_point);

// Cased and Case_Ignorable (Unicode's DerivedCoreProperties), for the final-sigma rule.
bool is_cased(int32_t code_point);
bool is_case_ignorable(int32_t code_point);

}  // namespace text
}  // namespace t2mx
