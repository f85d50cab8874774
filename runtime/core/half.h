// IEEE 754 binary16 <-> binary32 conversion, the one implementation for everything stored in
// fp16 (rig correctives, model tables and weights kept fp16, the converter's writer). Written as
// plain integer and float arithmetic without branches so the compiler vectorises loops that
// call it; exact for every finite half, infinities and NaNs included (the same bits as F16C's
// vcvtph2ps and NEON's fcvtl).
#pragma once

#include <cstdint>
#include <cstring>

namespace t2mx {

inline float bits_to_float(std::uint32_t bits) {
  float f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

inline std::uint32_t float_to_bits(float f) {
  std::uint32_t bits;
  std::memcpy(&bits, &f, sizeof bits);
  return bits;
}

// binary16 bits -> float. Normal halves: shift the exponent and mantissa into place and rebias
// by multiplying by 2^-112; subnormal halves: build 0.5 + m * 2^-24 and subtract 0.5.
inline float half_to_float(std::uint16_t half) {
  const std::uint32_t word = static_cast<std::uint32_t>(half) << 16;
  const std::uint32_t sign = word & 0x80000000u;
  const std::uint32_t twice = word + word;  // drops the sign
  const float normalized = bits_to_float((twice >> 4) + (0xE0u << 23)) * 0x1.0p-112f;
  const float denormalized = bits_to_float((twice >> 17) | (126u << 23)) - 0.5f;
  const std::uint32_t magnitude =
      twice < (1u << 27) ? float_to_bits(denormalized) : float_to_bits(normalized);
  return bits_to_float(sign | magnitude);
}

// float -> binary16 bits, rounding to nearest even; overflow gives infinity, NaN stays NaN.
inline std::uint16_t float_to_half(float value) {
  const std::uint32_t word = float_to_bits(value);
  const std::uint32_t sign = (word >> 16) & 0x8000u;
  const std::uint32_t abs = word & 0x7FFFFFFFu;
  if (abs > 0x7F800000u) return static_cast<std::uint16_t>(sign | 0x7E00u);   // NaN
  if (abs >= 0x477FF000u) return static_cast<std::uint16_t>(sign | 0x7C00u);  // rounds to inf
  if (abs < 0x38800000u) {
    // Subnormal or zero half: let float addition do the rounding at 2^-24 granularity.
    const float rounded = bits_to_float(abs) + 0.5f;
    return static_cast<std::uint16_t>(sign | (float_to_bits(rounded) - float_to_bits(0.5f)));
  }
  const std::uint32_t mantissa_odd = (abs >> 13) & 1u;
  const std::uint32_t rebiased = abs + 0xC8000FFFu + mantissa_odd;  // -112 exponent, round
  return static_cast<std::uint16_t>(sign | (rebiased >> 13));
}

}  // namespace t2mx
