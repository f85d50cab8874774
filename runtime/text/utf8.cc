// UTF-8 decoding after Unicode's table of well-formed byte sequences (Table 3-7): the first
// byte fixes the length and the allowed range of the second byte; later bytes are 80..BF.
#include "runtime/text/utf8.h"

namespace t2mx {
namespace text {
namespace {

struct LeadByte {
  int32_t length;  // 0: never starts a sequence
  uint8_t second_min;
  uint8_t second_max;
};

LeadByte classify_lead(uint8_t b) {
  if (b < 0x80) return {1, 0, 0};
  if (b < 0xC2) return {0, 0, 0};  // continuation bytes and overlong C0/C1
  if (b < 0xE0) return {2, 0x80, 0xBF};
  if (b == 0xE0) return {3, 0xA0, 0xBF};  // no overlong 3-byte forms
  if (b == 0xED) return {3, 0x80, 0x9F};  // no surrogates
  if (b < 0xF0) return {3, 0x80, 0xBF};
  if (b == 0xF0) return {4, 0x90, 0xBF};  // no overlong 4-byte forms
  if (b < 0xF4) return {4, 0x80, 0xBF};
  if (b == 0xF4) return {4, 0x80, 0x8F};  // nothing past U+10FFFF
  return {0, 0, 0};
}

}  // namespace

Utf8DecodeResult decode_utf8(const uint8_t* bytes, size_t size, int32_t* out, int32_t capacity) {
  Utf8DecodeResult result;
  size_t i = 0;
  while (i < size) {
    if (result.code_points == capacity) {
      result.output_full = true;
      break;
    }
    const LeadByte lead = classify_lead(bytes[i]);
    if (lead.length == 1) {
      out[result.code_points++] = bytes[i++];
      continue;
    }
    if (lead.length == 0) {
      out[result.code_points++] = kReplacementCharacter;
      ++result.replaced;
      ++i;
      continue;
    }
    int32_t code_point = bytes[i] & (0xFF >> (lead.length + 1));
    int32_t taken = 1;
    while (taken < lead.length && i + taken < size) {
      const uint8_t b = bytes[i + taken];
      const uint8_t lo = taken == 1 ? lead.second_min : 0x80;
      const uint8_t hi = taken == 1 ? lead.second_max : 0xBF;
      if (b < lo || b > hi) break;
      code_point = (code_point << 6) | (b & 0x3F);
      ++taken;
    }
    if (taken == lead.length) {
      out[result.code_points++] = code_point;
    } else {
      // The bytes taken so far are one maximal ill-formed subpart; decoding resumes at the
      // byte that broke it.
      out[result.code_points++] = kReplacementCharacter;
      ++result.replaced;
    }
    i += taken;
  }
  return result;
}

int32_t encode_utf8(int32_t code_point, uint8_t* out) {
  if (code_point < 0 || code_point > 0x10FFFF || (code_point >= 0xD800 && code_point <= 0xDFFF)) {
    code_point = kReplacementCharacter;
  }
  if (code_point < 0x80) {
    out[0] = static_cast<uint8_t>(code_point);
    return 1;
  }
  if (code_point < 0x800) {
    out[0] = static_cast<uint8_t>(0xC0 | (code_point >> 6));
    out[1] = static_cast<uint8_t>(0x80 | (code_point & 0x3F));
    return 2;
  }
  if (code_point < 0x10000) {
    out[0] = static_cast<uint8_t>(0xE0 | (code_point >> 12));
    out[1] = static_cast<uint8_t>(0x80 | ((code_point >> 6) & 0x3F));
    out[2] = static_cast<uint8_t>(0x80 | (code_point & 0x3F));
    return 3;
  }
  out[0] = static_cast<uint8_t>(0xF0 | (code_point >> 18));
  out[1] = static_cast<uint8_t>(0x80 | ((code_point >> 12) & 0x3F));
  out[2] = static_cast<uint8_t>(0x80 | ((code_point >> 6) & 0x3F));
  out[3] = static_cast<uint8_t>(0x80 | (code_point & 0x3F));
  return 4;
}

size_t utf8_prefix_within(const uint8_t* bytes, size_t size, size_t limit) {
  if (size <= limit) return size;
  // Step back over continuation bytes (at most 3) to the start of the character that the
  // limit cuts; if that character would end past the limit, cut before it.
  size_t start = limit;
  while (start > 0 && limit - start < 3 && (bytes[start] & 0xC0) == 0x80) --start;
  const LeadByte lead = classify_lead(bytes[start]);
  if (lead.length > 1 && start + lead.length > limit) return start;
  return limit;
}

}  // namespace text
}  // namespace t2mx
