// ScalarLanes: the 16-lane float vector of the fp32 kernels, in plain C++. The kernels of
// float_kernels_impl.h are written once over a 16-lane type; this one makes them the
// reference (the specification), and x86/float_lanes_avx2.h and arm/float_lanes_neon.h make
// the SIMD versions, which must give the same bits. So every operation here is the IEEE-754
// single-precision operation the SIMD instruction performs: fma() is std::fma (one rounding,
// as vfmadd / vfma), round() is round-half-even (as vroundps / vrndn), and nothing is
// contracted by the compiler (the kernels build with -ffp-contract=off). Include only from
// kernel files; internal to each (unnamed namespace).
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>

namespace t2mx::kernels {
namespace {

struct ScalarLanes {
  float v[16];

  static ScalarLanes zero() { return set1(0.0f); }
  static ScalarLanes set1(float x) {
    ScalarLanes r;
    for (float& e : r.v) e = x;
    return r;
  }
  static ScalarLanes load(const float* p) {
    ScalarLanes r;
    std::memcpy(r.v, p, sizeof r.v);
    return r;
  }
  // The first n (< 16) floats of p; the other lanes `fill`.
  static ScalarLanes load_partial(const float* p, int n, float fill = 0.0f) {
    ScalarLanes r = set1(fill);
    std::memcpy(r.v, p, sizeof(float) * static_cast<std::size_t>(n));
    return r;
  }
  // 16 IEEE binary16 values, converted exactly.
  static ScalarLanes load_half(const std::uint16_t* p) { return load_half_partial(p, 16); }
  static ScalarLanes load_half_partial(const std::uint16_t* p, int n) {
    ScalarLanes r = zero();
    for (int i = 0; i < n; ++i) r.v[i] = half_to_float(p[i]);
    return r;
  }
  void store(float* p) const { std::memcpy(p, v, sizeof v); }
  void store_partial(float* p, int n) const {
    std::memcpy(p, v, sizeof(float) * static_cast<std::size_t>(n));
  }

  friend ScalarLanes operator+(ScalarLanes a, const ScalarLanes& b) {
    for (int i = 0; i < 16; ++i) a.v[i] = a.v[i] + b.v[i];
    return a;
  }
  friend ScalarLanes operator-(ScalarLanes a, const ScalarLanes& b) {
    for (int i = 0; i < 16; ++i) a.v[i] = a.v[i] - b.v[i];
    return a;
  }
  friend ScalarLanes operator*(ScalarLanes a, const ScalarLanes& b) {
    for (int i = 0; i < 16; ++i) a.v[i] = a.v[i] * b.v[i];
    return a;
  }
  friend ScalarLanes operator/(ScalarLanes a, const ScalarLanes& b) {
    for (int i = 0; i < 16; ++i) a.v[i] = a.v[i] / b.v[i];
    return a;
  }
  // a * b + c with one rounding.
  static ScalarLanes fma(ScalarLanes a, const ScalarLanes& b, const ScalarLanes& c) {
    for (int i = 0; i < 16; ++i) a.v[i] = std::fma(a.v[i], b.v[i], c.v[i]);
    return a;
  }
  static ScalarLanes max(ScalarLanes a, const ScalarLanes& b) {
    for (int i = 0; i < 16; ++i) a.v[i] = a.v[i] > b.v[i] ? a.v[i] : b.v[i];
    return a;
  }
  static ScalarLanes min(ScalarLanes a, const ScalarLanes& b) {
    for (int i = 0; i < 16; ++i) a.v[i] = a.v[i] < b.v[i] ? a.v[i] : b.v[i];
    return a;
  }
  // Nearest integer, ties to even (the default rounding mode).
  static ScalarLanes round(ScalarLanes a) {
    for (float& e : a.v) e = std::nearbyint(e);
    return a;
  }
  // 2^n for lanes holding integers n in [-126, 127] (built in the exponent bits).
  static ScalarLanes exp2_integer(ScalarLanes n) {
    for (float& e : n.v) {
      const std::uint32_t bits = static_cast<std::uint32_t>(static_cast<std::int32_t>(e) + 127)
                                 << 23;
      std::memcpy(&e, &bits, 4);
    }
    return n;
  }
  // Lanes >= n set to 0.
  static ScalarLanes keep_first(ScalarLanes a, int n) {
    for (int i = n; i < 16; ++i) a.v[i] = 0.0f;
    return a;
  }

  // The fixed reduction tree every ISA uses: lanes k += k + 8, then k += k + 4, k += k + 2,
  // and lane 0 + lane 1.
  float reduce_sum() const {
    float t[16];
    std::memcpy(t, v, sizeof t);
    for (int w = 8; w >= 2; w /= 2) {
      for (int k = 0; k < w; ++k) t[k] = t[k] + t[k + w];
    }
    return t[0] + t[1];
  }
  float reduce_max() const {
    float m = v[0];
    for (int i = 1; i < 16; ++i) m = v[i] > m ? v[i] : m;
    return m;
  }

  static float half_to_float(std::uint16_t h) {
    const std::uint32_t sign = static_cast<std::uint32_t>(h & 0x8000u) << 16;
    const std::uint32_t exponent = (h >> 10) & 0x1fu, mantissa = h & 0x3ffu;
    std::uint32_t bits;
    if (exponent == 0) {
      if (mantissa == 0) {
        bits = sign;
      } else {  // subnormal half: normalise
        int e = -1;
        std::uint32_t m = mantissa;
        do {
          ++e;
          m <<= 1;
        } while ((m & 0x400u) == 0);
        bits = sign | static_cast<std::uint32_t>(127 - 15 - e) << 23 | (m & 0x3ffu) << 13;
      }
    } else if (exponent == 31) {
      bits = sign | 0x7f800000u | mantissa << 13;
    } else {
      bits = sign | (exponent + 112) << 23 | mantissa << 13;
    }
    float f;
    std::memcpy(&f, &bits, 4);
    return f;
  }
};

}  // namespace
}  // namespace t2mx::kernels
