// Character classes from utf8proc's general categories, plus the few code points whose
// property is not implied by their category (listed from Unicode's PropList and
// DerivedCoreProperties and checked against Python).
#include "runtime/text/unicode_classes.h"

#include <utf8proc.h>

namespace t2mx {
namespace text {

bool is_white_space(int32_t c) {
  return (c >= 0x09 && c <= 0x0D) || c == 0x20 || c == 0x85 || c == 0xA0 || c == 0x1680 ||
         (c >= 0x2000 && c <= 0x200A) || c == 0x2028 || c == 0x2029 || c == 0x202F || c == 0x205F ||
         c == 0x3000;
}

SplitClass split_class(int32_t c) {
  if (c < 0x80) {  // the common case, without a table lookup
    if ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z')) return SplitClass::kLetter;
    if (c >= '0' && c <= '9') return SplitClass::kNumber;
    return is_white_space(c) ? SplitClass::kSpace : SplitClass::kOther;
  }
  if (is_white_space(c)) return SplitClass::kSpace;
  if (c == 0x345) return SplitClass::kUnmatched;
  switch (utf8proc_category(c)) {
    case UTF8PROC_CATEGORY_LU:
    case UTF8PROC_CATEGORY_LL:
    case UTF8PROC_CATEGORY_LT:
    case UTF8PROC_CATEGORY_LM:
    case UTF8PROC_CATEGORY_LO:
      return SplitClass::kLetter;
    case UTF8PROC_CATEGORY_ND:
    case UTF8PROC_CATEGORY_NL:
    case UTF8PROC_CATEGORY_NO:
      return SplitClass::kNumber;
    default:
      return SplitClass::kOther;
  }
}

bool is_cased(int32_t c) {
  switch (utf8proc_category(c)) {
    case UTF8PROC_CATEGORY_LU:
    case UTF8PROC_CATEGORY_LL:
    case UTF8PROC_CATEGORY_LT:
      return true;
    default:
      break;
  }
  // Other_Lowercase / Other_Uppercase outside those categories (ordinal indicators, Roman
  // numerals, circled and squared Latin letters). Modifier letters with Other_Lowercase are
  // Case_Ignorable too, and the final-sigma rule skips those before asking this.
  return c == 0xAA || c == 0xBA || (c >= 0x2160 && c <= 0x217F) || (c >= 0x24B6 && c <= 0x24E9) ||
         (c >= 0x1F130 && c <= 0x1F149) || (c >= 0x1F150 && c <= 0x1F169) ||
         (c >= 0x1F170 && c <= 0x1F189);
}

bool is_case_ignorable(int32_t c) {
  switch (utf8proc_category(c)) {
    case UTF8PROC_CATEGORY_MN:
    case UTF8PROC_CATEGORY_ME:
    case UTF8PROC_CATEGORY_CF:
    case UTF8PROC_CATEGORY_LM:
    case UTF8PROC_CATEGORY_SK:
      return true;
    default:
      break;
  }
  // Word_Break MidLetter, MidNumLet and Single_Quote.
  switch (c) {
    case 0x27:
    case 0x2E:
    case 0x3A:
    case 0xB7:
    case 0x387:
    case 0x55F:
    case 0x5F4:
    case 0x2018:
    case 0x2019:
    case 0x2024:
    case 0x2027:
    case 0xFE13:
    case 0xFE52:
    case 0xFE55:
    case 0xFF07:
    case 0xFF0E:
    case 0xFF1A:
      return true;
    default:
      return false;
  }
}

}  // namespace text
}  // namespace t2mx
