// Python's html.unescape, step for step: the same pattern
//   &(#[0-9]+;?|#[xX][0-9a-fA-F]+;?|[^\t\n\f <&#;]{1,32};?)
// scanned left to right, and the same replacement rules (Lib/html/__init__.py).
#include "runtime/text/html_unescape.h"

#include <cstring>

namespace t2mx {
namespace text {
namespace {

struct NamedReference {
  const char* name;
  int32_t first;
  int32_t second;  // 0 when the reference stands for one code point
};

constexpr NamedReference kNamedReferences[] = {
#include "runtime/text/html_entity_table.inc"
};
constexpr int32_t kNamedReferenceCount =
    static_cast<int32_t>(sizeof(kNamedReferences) / sizeof(kNamedReferences[0]));
constexpr int32_t kLongestName = 33;  // 32 name characters and the ';'

// Windows-1252 meanings that HTML5 gives numeric references 0x80..0x9F (and NUL, CR).
constexpr int32_t kWindows1252[32] = {
    0x20AC, 0x81,   0x201A, 0x0192, 0x201E, 0x2026, 0x2020, 0x2021, 0x02C6, 0x2030, 0x0160,
    0x2039, 0x0152, 0x8D,   0x017D, 0x8F,   0x90,   0x2018, 0x2019, 0x201C, 0x201D, 0x2022,
    0x2013, 0x2014, 0x02DC, 0x2122, 0x0161, 0x203A, 0x0153, 0x9D,   0x017E, 0x0178};

// Code points that a numeric reference may not produce; Python drops them.
bool is_forbidden_code_point(uint64_t cp) {
  if ((cp >= 0x1 && cp <= 0x8) || cp == 0xB || (cp >= 0xE && cp <= 0x1F)) return true;
  if (cp >= 0x7F && cp <= 0x9F) return true;
  if (cp >= 0xFDD0 && cp <= 0xFDEF) return true;
  return (cp & 0xFFFE) == 0xFFFE && cp <= 0x10FFFF;  // U+xFFFE and U+xFFFF of every plane
}

bool is_digit(int32_t c) {
  return c >= '0' && c <= '9';
}
int32_t hex_value(int32_t c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}
// Characters that end a named reference's name.
bool ends_name(int32_t c) {
  return c == '\t' || c == '\n' || c == '\f' || c == ' ' || c == '<' || c == '&' || c == '#' ||
         c == ';';
}

// Binary search of the sorted table; `name` is ASCII of `length` bytes.
const NamedReference* find_name(const char* name, int32_t length) {
  int32_t lo = 0;
  int32_t hi = kNamedReferenceCount;
  while (lo < hi) {
    const int32_t mid = (lo + hi) / 2;
    const char* candidate = kNamedReferences[mid].name;
    int cmp = std::strncmp(candidate, name, static_cast<size_t>(length));
    if (cmp == 0 && candidate[length] != '\0') cmp = 1;  // candidate is longer
    if (cmp == 0) return &kNamedReferences[mid];
    if (cmp < 0) {
      lo = mid + 1;
    } else {
      hi = mid;
    }
  }
  return nullptr;
}

class Writer {
 public:
  Writer(int32_t* out, int32_t capacity) : out_(out), capacity_(capacity) {}
  void put(int32_t c) {
    if (size_ < capacity_) {
      out_[size_++] = c;
    } else {
      full_ = true;
    }
  }
  void put_range(const int32_t* in, int32_t n) {
    for (int32_t i = 0; i < n; ++i) put(in[i]);
  }
  int32_t size() const { return size_; }
  bool full() const { return full_; }

 private:
  int32_t* out_;
  int32_t capacity_;
  int32_t size_ = 0;
  bool full_ = false;
};

// Handles "&#..." at in[0] == '&'. Returns the code points consumed (0: no match).
int32_t numeric_reference(const int32_t* in, int32_t size, Writer* out) {
  if (size < 3 || in[1] != '#') return 0;
  const bool hex = in[2] == 'x' || in[2] == 'X';
  int32_t i = hex ? 3 : 2;
  const int32_t digits_start = i;
  uint64_t value = 0;
  bool huge = false;
  while (i < size && (hex ? hex_value(in[i]) >= 0 : is_digit(in[i]))) {
    const uint64_t digit = static_cast<uint64_t>(hex ? hex_value(in[i]) : in[i] - '0');
    value = value * (hex ? 16 : 10) + digit;
    if (value > 0x10FFFF) {  // stays "too large" and never overflows
      huge = true;
      value = 0x110000;
    }
    ++i;
  }
  if (i == digits_start) return 0;
  if (i < size && in[i] == ';') ++i;
  if (!huge && value < 0xA0 && (value == 0 || value == 0x0D || value >= 0x80)) {
    out->put(value == 0 ? 0xFFFD : value == 0x0D ? 0x0D : kWindows1252[value - 0x80]);
  } else if (huge || (value >= 0xD800 && value <= 0xDFFF)) {
    out->put(0xFFFD);
  } else if (!is_forbidden_code_point(value)) {
    out->put(static_cast<int32_t>(value));
  }
  return i;
}

// Handles "&name" at in[0] == '&'. Returns the code points consumed (0: no match).
int32_t named_reference(const int32_t* in, int32_t size, Writer* out) {
  int32_t length = 0;  // of the name, without the '&'
  while (length < 32 && 1 + length < size && !ends_name(in[1 + length])) ++length;
  if (length == 0) return 0;
  if (1 + length < size && in[1 + length] == ';') ++length;
  // Every name in the table is ASCII; a name with anything else can only match by a prefix.
  char name[kLongestName + 1];
  int32_t ascii_length = 0;
  while (ascii_length < length && in[1 + ascii_length] > 0 && in[1 + ascii_length] < 0x80) {
    name[ascii_length] = static_cast<char>(in[1 + ascii_length]);
    ++ascii_length;
  }
  name[ascii_length] = '\0';
  const NamedReference* match = nullptr;
  int32_t matched = 0;
  if (ascii_length == length) {
    match = find_name(name, length);
    matched = length;
  }
  // Longest prefix of at least two characters, shorter than the whole (as Python tries them).
  for (int32_t x = (ascii_length < length ? ascii_length : length - 1); !match && x >= 2; --x) {
    match = find_name(name, x);
    matched = x;
  }
  if (!match) {
    out->put_range(in, 1 + length);  // "&" + the name, unchanged
    return 1 + length;
  }
  out->put(match->first);
  if (match->second != 0) out->put(match->second);
  out->put_range(in + 1 + matched, length - matched);
  return 1 + length;
}

}  // namespace

HtmlUnescapeResult html_unescape(const int32_t* in, int32_t size, int32_t* out, int32_t capacity) {
  Writer writer(out, capacity);
  int32_t i = 0;
  while (i < size) {
    if (in[i] != '&') {
      writer.put(in[i++]);
      continue;
    }
    int32_t used = numeric_reference(in + i, size - i, &writer);
    if (used == 0 && !(i + 1 < size && in[i + 1] == '#')) {
      used = named_reference(in + i, size - i, &writer);
    }
    if (used == 0) {
      writer.put(in[i++]);  // a lone '&' (or "&#" with no digits) stays
    } else {
      i += used;
    }
  }
  HtmlUnescapeResult result;
  result.code_points = writer.size();
  result.output_full = writer.full();
  return result;
}

}  // namespace text
}  // namespace t2mx
