// ftfy's fixes as tables (ftfy/chardata.py and ftfy/fixes.py, version 6): ANSI_RE for terminal
// escapes, the sloppy Windows-1252 reading of U+0080..U+009F, LIGATURES, WIDTH_MAP (U+3000 and
// the NFKC form of U+FF01..U+FFEF), SINGLE_QUOTE_RE / DOUBLE_QUOTE_RE, CONTROL_CHARS.
#include "runtime/text/ftfy_character_fixes.h"

#include <utf8proc.h>

namespace t2mx {
namespace text {
namespace {

// Windows-1252 for 0x80..0x9F; the five bytes it leaves undefined stay as they are ("sloppy").
constexpr int32_t kSloppyWindows1252[32] = {
    0x20AC, 0x81,   0x201A, 0x0192, 0x201E, 0x2026, 0x2020, 0x2021, 0x02C6, 0x2030, 0x0160,
    0x2039, 0x0152, 0x8D,   0x017D, 0x8F,   0x90,   0x2018, 0x2019, 0x201C, 0x201D, 0x2022,
    0x2013, 0x2014, 0x02DC, 0x2122, 0x0161, 0x203A, 0x0153, 0x9D,   0x017E, 0x0178};

bool is_removed_control(int32_t c) {
  return (c >= 0x00 && c <= 0x08) || c == 0x0B || (c >= 0x0E && c <= 0x1F) || c == 0x7F ||
         (c >= 0x206A && c <= 0x206F) || c == 0xFEFF || (c >= 0xFFF9 && c <= 0xFFFC) ||
         (c >= 0x1D173 && c <= 0x1D17A) || (c >= 0xE0000 && c <= 0xE007F);
}

// "\x1b[" then digits and ';' then one ASCII letter (ftfy's ANSI_RE; \d is any decimal digit).
int32_t terminal_escape_length(const int32_t* in, int32_t size, int32_t at) {
  if (in[at] != 0x1B || at + 1 >= size || in[at + 1] != '[') return 0;
  int32_t i = at + 2;
  while (i < size && (in[i] == ';' || utf8proc_category(in[i]) == UTF8PROC_CATEGORY_ND)) ++i;
  if (i < size && ((in[i] >= 'a' && in[i] <= 'z') || (in[i] >= 'A' && in[i] <= 'Z'))) {
    return i + 1 - at;
  }
  return 0;
}

// The letters a Latin ligature stands for, or null.
const char* ligature_letters(int32_t c) {
  switch (c) {
    case 0x132:
      return "IJ";
    case 0x133:
      return "ij";
    case 0xFB00:
      return "ff";
    case 0xFB01:
      return "fi";
    case 0xFB02:
      return "fl";
    case 0xFB03:
      return "ffi";
    case 0xFB04:
      return "ffl";
    case 0xFB06:
      return "st";
    default:
      return nullptr;
  }
}

class Output {
 public:
  Output(int32_t* out, int32_t capacity) : out_(out), capacity_(capacity) {}
  bool put(int32_t c) {
    if (size_ == capacity_) {
      full_ = true;
      return false;
    }
    out_[size_++] = c;
    return true;
  }
  int32_t size() const { return size_; }
  bool full() const { return full_; }

 private:
  int32_t* out_;
  int32_t capacity_;
  int32_t size_ = 0;
  bool full_ = false;
};

}  // namespace

CleaningResult apply_ftfy_character_fixes(const int32_t* in, int32_t size, int32_t* out,
                                          int32_t capacity) {
  Output output(out, capacity);
  for (int32_t i = 0; i < size && !output.full(); ++i) {
    if (const int32_t skip = terminal_escape_length(in, size, i)) {
      i += skip - 1;
      continue;
    }
    int32_t c = in[i];
    if (c >= 0x80 && c <= 0x9F) c = kSloppyWindows1252[c - 0x80];  // fix_c1_controls
    if (const char* letters = ligature_letters(c)) {               // fix_latin_ligatures
      for (const char* l = letters; *l != '\0'; ++l) output.put(*l);
      continue;
    }
    if (c == 0xFB05) {  // ﬅ -> ſt
      output.put(0x17F);
      output.put('t');
      continue;
    }
    if (c == 0x3000) c = ' ';  // fix_character_width
    if (c >= 0xFF01 && c <= 0xFFEF) {
      // NFKC of the one code point: compatibility decomposition, then composition.
      int32_t nfkc[8];
      int boundclass = 0;
      utf8proc_ssize_t n = utf8proc_decompose_char(
          c, nfkc, 8, static_cast<utf8proc_option_t>(UTF8PROC_DECOMPOSE | UTF8PROC_COMPAT),
          &boundclass);
      if (n > 0 && n <= 8) {
        n = utf8proc_normalize_utf32(nfkc, n, static_cast<utf8proc_option_t>(UTF8PROC_COMPOSE));
        for (utf8proc_ssize_t k = 0; k < n; ++k) output.put(nfkc[k]);
        continue;
      }
    }
    if (c == 0x2BC || (c >= 0x2018 && c <= 0x201B)) c = '\'';  // uncurl_quotes
    if (c >= 0x201C && c <= 0x201F) c = '"';
    if (is_removed_control(c)) continue;  // remove_control_chars
    output.put(c);
  }
  CleaningResult result;
  result.code_points = output.size();
  result.output_full = output.full();
  return result;
}

}  // namespace text
}  // namespace t2mx
