// GPT-2's reversible byte alphabet, which CLIP's vocabulary is written in (bytes_to_unicode):
// every byte stands for one printable code point, so a merge list is plain text. The printable
// bytes ! .. ~, ¡ .. ¬ and ® .. ÿ stand for themselves; the other 68 bytes, in increasing
// order, for U+0100, U+0101, ... The vocabulary's first 256 ids are the bytes in the order the
// alphabet lists them (the printable ones first), the next 256 the same with "</w>".
#pragma once

#include <cstdint>

namespace t2mx {
namespace text {

// The code point that stands for `byte`.
int32_t byte_to_alphabet(uint8_t byte);
// The byte that `code_point` stands for, or -1 when it is not in the alphabet.
int32_t alphabet_to_byte(int32_t code_point);
// The vocabulary id of `byte` as a word-inner symbol (0..255); +256 is its "</w>" form.
int32_t byte_symbol_id(uint8_t byte);
// The byte of symbol id `id` (0..255).
uint8_t symbol_id_byte(int32_t id);

}  // namespace text
}  // namespace t2mx
