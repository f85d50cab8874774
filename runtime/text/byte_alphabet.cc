// The alphabet is computed, not tabled: its rule is short and the three functions are cheap.
#include "runtime/text/byte_alphabet.h"

namespace t2mx {
namespace text {
namespace {

bool stands_for_itself(int32_t b) {
  return (b >= '!' && b <= '~') || (b >= 0xA1 && b <= 0xAC) || (b >= 0xAE && b <= 0xFF);
}

// Number of bytes below `b` that do not stand for themselves.
int32_t shifted_below(int32_t b) {
  int32_t n = b < '!' ? b : 33;                    // 0x00..0x20
  if (b > '~') n += (b < 0xA1 ? b : 0xA1) - 0x7F;  // 0x7F..0xA0
  if (b > 0xAD) n += 1;                            // 0xAD
  return n;
}

}  // namespace

int32_t byte_to_alphabet(uint8_t byte) {
  return stands_for_itself(byte) ? byte : 0x100 + shifted_below(byte);
}

int32_t alphabet_to_byte(int32_t code_point) {
  if (code_point >= 0 && code_point <= 0xFF) {
    return stands_for_itself(code_point) ? code_point : -1;
  }
  const int32_t index = code_point - 0x100;
  if (index < 0 || index >= 68) return -1;
  for (int32_t b = 0; b < 256; ++b) {
    if (!stands_for_itself(b) && shifted_below(b) == index) return b;
  }
  return -1;
}

int32_t byte_symbol_id(uint8_t byte) {
  // Printable bytes come first, in increasing order, then the shifted ones.
  if (stands_for_itself(byte)) {
    return byte - '!' - (byte > '~' ? 0xA1 - 0x7F : 0) - (byte > 0xAD ? 1 : 0);
  }
  return 188 + shifted_below(byte);
}

uint8_t symbol_id_byte(int32_t id) {
  for (int32_t b = 0; b < 256; ++b) {
    if (byte_symbol_id(static_cast<uint8_t>(b)) == id) return static_cast<uint8_t>(b);
  }
  return 0;
}

}  // namespace text
}  // namespace t2mx
