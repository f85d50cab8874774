// UTF-8 decoding with replacement and encoding, over caller buffers (no heap). The tokenizer's
// input is untrusted bytes: every ill-formed sequence becomes U+FFFD, never a crash.
#pragma once

#include <cstddef>
#include <cstdint>

namespace t2mx {
namespace text {

inline constexpr int32_t kReplacementCharacter = 0xFFFD;

struct Utf8DecodeResult {
  int32_t code_points = 0;   // written to the output
  int32_t replaced = 0;      // ill-formed subsequences replaced by U+FFFD
  bool output_full = false;  // stopped early: the output could not hold more
};

// Decodes `size` bytes into at most `capacity` code points. Each maximal ill-formed subpart
// (Unicode's "best practice", the rule Python's bytes.decode('utf-8', 'replace') follows) becomes
// one U+FFFD, so surrogates, overlong forms and truncated sequences are all replaced.
Utf8DecodeResult decode_utf8(const uint8_t* bytes, size_t size, int32_t* out, int32_t capacity);

// Writes the UTF-8 form of `code_point` (a scalar value; anything else is written as U+FFFD) to
// `out` (4 bytes of room) and returns its length, 1 to 4.
int32_t encode_utf8(int32_t code_point, uint8_t* out);

// The longest prefix of `bytes` of at most `limit` bytes that does not end inside a sequence
// that would continue past the limit: cutting there never splits a well-formed character.
size_t utf8_prefix_within(const uint8_t* bytes, size_t size, size_t limit);

}  // namespace text
}  // namespace t2mx
